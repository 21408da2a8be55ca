<library path="lib/librhizodem_nodelets">
  <class name="rhizodem/SoilSim" type="rhizodem::SoilSimNodelet" base_class_type="nodelet::Nodelet">
    <description>The DEM of soil and root (see the soil_sim node).</description>
  </class>
  <class name="rhizodem/RootGrowth" type="rhizodem::RootGrowthNodelet" base_class_type="nodelet::Nodelet">
    <description>The meristem's growth rules (see the root_growth node).</description>
  </class>
  <class name="rhizodem/Recorder" type="rhizodem::RecorderNodelet" base_class_type="nodelet::Nodelet">
    <description>Writes the run to a bag (see the recorder node).</description>
  </class>
</library>
