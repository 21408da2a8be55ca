<!-- One root experiment as a ROS graph: soil_sim (the DEM), root_growth (the
     meristem's growth rules) and recorder (the bag), by default as nodelets in
     one process (zero-copy); nodelets:=false runs them as three processes.
     The launch ends when the bag is written.
       roslaunch rhizodem experiment.launch bag:=/tmp/run.bag
       roslaunch rhizodem experiment.launch kb:=0.1 s:=1.2 x:=0.4 rviz:=true bag:=/tmp/run2.bag
     Empty kb / s / x / max_depth keep the scene file's value. -->
<launch>
  <arg name="sample" default="$(find rhizodem)/config/samples/reference.sample"
       doc="prepared soil sample (scripts/rhizodem prepare)"/>
  <arg name="scene" default="$(find rhizodem)/config/grow_default.yaml"
       doc="grow or penetrometer scene file (YAML)"/>
  <arg name="kb" default="" doc="K_b, meristem joint stiffness [N m/rad] (root.kb)"/>
  <arg name="s" default="" doc="gap ratio s = d_root / d_gap [-] (root.gap_ratio)"/>
  <arg name="x" default="" doc="seed position, fraction of the box width [-] (root.seed_x)"/>
  <arg name="max_depth" default="" doc="stop at this tip depth [m] (root.max_depth)"/>
  <arg name="bag" default="$(env HOME)/rhizodem_run.bag" doc="bag to write (must end in .bag)"/>
  <arg name="overwrite" default="false" doc="replace an existing bag"/>
  <arg name="record" default="true" doc="run the recorder (soil_sim waits for it)"/>
  <arg name="wait_for_recorder" default="$(arg record)"
       doc="soil_sim waits until a recorder subscribes to all its topics (set true with record:=false when a recorder is started apart from this launch)"/>
  <arg name="rviz" default="false" doc="show the run live in rviz (markers node + rviz)"/>
  <arg name="nodelets" default="true" doc="one process (true) or three (false)"/>
  <arg name="particles_interval" default="20000" doc="steps between particle states"/>
  <arg name="contacts_interval" default="20000" doc="steps between contact networks"/>
  <arg name="root_state_interval" default="1000" doc="steps between root states"/>
  <arg name="clock_interval" default="1000" doc="steps between /clock messages"/>
  <arg name="progress_period" default="10" doc="wall seconds between progress lines"/>
  <arg name="required" default="$(eval not arg('rviz'))"
       doc="end the launch when soil_sim or the recorder ends (default: yes, unless rviz is on, which stays open on the final state)"/>

  <param name="/use_sim_time" value="true"/>
  <!-- progress lines reach a log file or pipe as they are written -->
  <env name="ROSCONSOLE_STDOUT_LINE_BUFFERED" value="1"/>

  <arg name="manager" value="rhizodem_manager"/>
  <node if="$(arg nodelets)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager"
        output="screen" required="$(arg required)"/>

  <node name="soil_sim" output="screen" clear_params="true" required="$(arg required)"
        pkg="$(eval 'nodelet' if arg('nodelets') else 'rhizodem')"
        type="$(eval 'nodelet' if arg('nodelets') else 'soil_sim')"
        args="$(eval 'load rhizodem/SoilSim ' + arg('manager') if arg('nodelets') else '')">
    <param name="sample" value="$(arg sample)"/>
    <param name="scene" value="$(arg scene)"/>
    <param if="$(eval arg('kb') != '')" name="kb" value="$(arg kb)"/>
    <param if="$(eval arg('s') != '')" name="gap_ratio" value="$(arg s)"/>
    <param if="$(eval arg('x') != '')" name="seed_x" value="$(arg x)"/>
    <param if="$(eval arg('max_depth') != '')" name="max_depth" value="$(arg max_depth)"/>
    <param name="particles_interval" value="$(arg particles_interval)"/>
    <param name="contacts_interval" value="$(arg contacts_interval)"/>
    <param name="diagnostics_interval" value="$(arg particles_interval)"/>
    <param name="root_state_interval" value="$(arg root_state_interval)"/>
    <param name="clock_interval" value="$(arg clock_interval)"/>
    <param name="progress_period" value="$(arg progress_period)"/>
    <param name="wait_for_recorder" value="$(arg wait_for_recorder)"/>
  </node>

  <node name="root_growth" output="screen" clear_params="true"
        pkg="$(eval 'nodelet' if arg('nodelets') else 'rhizodem')"
        type="$(eval 'nodelet' if arg('nodelets') else 'root_growth')"
        args="$(eval 'load rhizodem/RootGrowth ' + arg('manager') if arg('nodelets') else '')">
    <param name="scene" value="$(arg scene)"/>
    <param if="$(eval arg('kb') != '')" name="kb" value="$(arg kb)"/>
    <param if="$(eval arg('s') != '')" name="gap_ratio" value="$(arg s)"/>
    <param if="$(eval arg('x') != '')" name="seed_x" value="$(arg x)"/>
    <param if="$(eval arg('max_depth') != '')" name="max_depth" value="$(arg max_depth)"/>
  </node>

  <node if="$(arg record)" name="recorder" output="screen" clear_params="true" required="$(arg required)"
        pkg="$(eval 'nodelet' if arg('nodelets') else 'rhizodem')"
        type="$(eval 'nodelet' if arg('nodelets') else 'recorder')"
        args="$(eval 'load rhizodem/Recorder ' + arg('manager') if arg('nodelets') else '')">
    <param name="bag" value="$(arg bag)"/>
    <param name="overwrite" value="$(arg overwrite)"/>
  </node>

  <!-- rviz:=true: the run live, drawn by the markers node. -->
  <group if="$(arg rviz)">
    <node pkg="rhizodem" type="markers" name="markers" output="screen"/>
    <node pkg="rviz" type="rviz" name="rviz" args="-d $(find rhizodem)/config/rhizodem.rviz"/>
  </group>
</launch>
