<launch>
  <!-- rviz with the package's view: robot, tf, map, inflated map, roadmap, plan, trajectory,
       trail and goal. -->
  <arg name="config" default="$(find diff_drive_nav)/rviz/diff_drive_nav.rviz" doc="rviz config file"/>
  <node pkg="rviz" type="rviz" name="rviz" args="-d $(arg config)" required="false"/>
</launch>
