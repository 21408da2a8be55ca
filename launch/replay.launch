<!-- Replays a recorded bag (particles, contacts, root_state, cap_force) in sim time
     and shows it in rviz through the markers node.
     roslaunch rhizodem replay.launch bag:=/path/to/run.bag loop:=true -->
<launch>
  <arg name="bag" doc="bag file to replay (absolute path; required)"/>
  <arg name="rate" default="1" doc="playback speed factor (rosbag play -r)"/>
  <arg name="loop" default="false" doc="replay the bag over and over"/>
  <arg name="rviz" default="true" doc="start rviz with config/rhizodem.rviz"/>
  <arg name="start" default="0" doc="start this many seconds (sim time) into the bag (rosbag play -s)"/>

  <!-- Before any node starts: every node reads /clock from the bag. -->
  <param name="/use_sim_time" value="true"/>

  <!-- -d 1: one second between advertising and playing, for the subscribers to connect. -->
  <node if="$(arg loop)" pkg="rosbag" type="play" name="play" output="screen"
        args="--clock --loop -d 1 -r $(arg rate) -s $(arg start) $(arg bag)"/>
  <node unless="$(arg loop)" pkg="rosbag" type="play" name="play" output="screen"
        args="--clock -d 1 -r $(arg rate) -s $(arg start) $(arg bag)"/>

  <node pkg="rhizodem" type="markers" name="markers" output="screen" required="true"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" required="true"
        args="-d $(find rhizodem)/config/rhizodem.rviz"/>
</launch>
