<!-- Prepares a soil sample from a scene file with the ROS-free batch front end
     (roslaunch starts it like a node; it needs no master and publishes nothing).
     roslaunch rhizodem prepare_sample.launch scene:=$(rospack find rhizodem)/config/small_sample.yaml out:=/tmp/small.sample -->
<launch>
  <arg name="scene" default="$(find rhizodem)/config/reference_sample.yaml"
       doc="scene file (YAML) with scene: sediment or scene: removal"/>
  <arg name="out" default="$(env HOME)/rhizodem_sample.sample"
       doc="sample file to write (a removal scene also writes OUT.phi.csv)"/>
  <node pkg="rhizodem" type="rhizodem_cli" name="prepare_sample" output="screen" required="true"
        args="prepare $(arg scene) -o $(arg out)"/>
</launch>
