<!-- A cluttered workspace: 32 random capsules (Python random, seed 5) around the robot, 0.4 to
     0.95 m from its axis, plus the table: 33 capsules. -->
<mujoco model="cluttered">
  <include file="../ur5/ur5_common.xml"/>
  <default>
    <default class="obstacle">
      <geom type="capsule" contype="1" conaffinity="1" rgba="0.8 0.35 0.3 0.9"/>
    </default>
  </default>
  <visual>
    <global offwidth="1920" offheight="1080"/>
  </visual>
  <worldbody>
    <light name="sun" pos="0 0 3" dir="0 0 -1" directional="true"/>
    <camera name="overview" mode="targetbody" target="ur5_mount" pos="2.2 -1.9 1.6"/>
    <body name="ur5_mount">
      <include file="../ur5/ur5_arm.xml"/>
    </body>
    <geom name="obs_table" class="obstacle" fromto="-0.6 0 -0.49 0.6 0 -0.49" size="0.5" rgba="0.6 0.5 0.4 1"/>
    <geom name="obs_clutter00" class="obstacle" fromto="0.043 0.808 0.680 0.034 0.675 0.931" size="0.021"/>
    <geom name="obs_clutter01" class="obstacle" fromto="-0.659 0.191 0.589 -0.571 0.266 0.744" size="0.026"/>
    <geom name="obs_clutter02" class="obstacle" fromto="0.646 0.199 0.143 0.603 0.428 -0.018" size="0.039"/>
    <geom name="obs_clutter03" class="obstacle" fromto="-0.177 0.432 0.170 -0.108 0.501 0.194" size="0.042"/>
    <geom name="obs_clutter04" class="obstacle" fromto="-0.087 -0.598 0.874 -0.135 -0.409 1.092" size="0.033"/>
    <geom name="obs_clutter05" class="obstacle" fromto="-0.343 -0.715 0.891 -0.091 -0.769 0.997" size="0.027"/>
    <geom name="obs_clutter06" class="obstacle" fromto="-0.284 -0.569 0.284 -0.319 -0.465 0.092" size="0.020"/>
    <geom name="obs_clutter07" class="obstacle" fromto="0.468 -0.666 0.292 0.343 -0.650 0.396" size="0.032"/>
    <geom name="obs_clutter08" class="obstacle" fromto="-0.738 -0.236 1.105 -0.738 -0.316 0.848" size="0.020"/>
    <geom name="obs_clutter09" class="obstacle" fromto="0.543 -0.625 0.666 0.568 -0.617 0.533" size="0.044"/>
    <geom name="obs_clutter10" class="obstacle" fromto="0.004 0.475 0.858 -0.041 0.541 1.009" size="0.033"/>
    <geom name="obs_clutter11" class="obstacle" fromto="-0.671 -0.486 0.729 -0.616 -0.552 0.793" size="0.044"/>
    <geom name="obs_clutter12" class="obstacle" fromto="0.285 -0.445 0.511 0.201 -0.313 0.749" size="0.034"/>
    <geom name="obs_clutter13" class="obstacle" fromto="0.195 -0.574 0.319 0.271 -0.471 0.118" size="0.045"/>
    <geom name="obs_clutter14" class="obstacle" fromto="-0.405 -0.188 0.982 -0.527 -0.106 0.992" size="0.035"/>
    <geom name="obs_clutter15" class="obstacle" fromto="0.800 -0.223 0.498 0.843 -0.247 0.403" size="0.032"/>
    <geom name="obs_clutter16" class="obstacle" fromto="-0.549 -0.589 0.629 -0.626 -0.671 0.861" size="0.023"/>
    <geom name="obs_clutter17" class="obstacle" fromto="-0.247 -0.555 0.914 -0.509 -0.476 0.791" size="0.041"/>
    <geom name="obs_clutter18" class="obstacle" fromto="0.967 -0.279 0.477 0.828 -0.260 0.550" size="0.030"/>
    <geom name="obs_clutter19" class="obstacle" fromto="0.371 -0.307 0.897 0.317 -0.364 1.081" size="0.028"/>
    <geom name="obs_clutter20" class="obstacle" fromto="0.119 -0.511 0.698 0.007 -0.378 0.887" size="0.039"/>
    <geom name="obs_clutter21" class="obstacle" fromto="0.423 0.743 0.793 0.381 0.599 0.750" size="0.032"/>
    <geom name="obs_clutter22" class="obstacle" fromto="0.328 0.807 0.233 0.270 0.728 0.425" size="0.020"/>
    <geom name="obs_clutter23" class="obstacle" fromto="-0.044 -0.596 0.697 0.050 -0.805 0.680" size="0.040"/>
    <geom name="obs_clutter24" class="obstacle" fromto="0.425 0.383 0.663 0.306 0.547 0.839" size="0.042"/>
    <geom name="obs_clutter25" class="obstacle" fromto="-0.704 0.129 0.956 -0.835 0.104 0.961" size="0.041"/>
    <geom name="obs_clutter26" class="obstacle" fromto="0.914 -0.071 0.677 0.899 -0.190 0.736" size="0.040"/>
    <geom name="obs_clutter27" class="obstacle" fromto="0.347 0.729 0.422 0.381 0.512 0.478" size="0.038"/>
    <geom name="obs_clutter28" class="obstacle" fromto="-0.244 -0.462 0.433 -0.201 -0.240 0.505" size="0.036"/>
    <geom name="obs_clutter29" class="obstacle" fromto="0.392 -0.103 0.338 0.441 -0.048 0.192" size="0.025"/>
    <geom name="obs_clutter30" class="obstacle" fromto="-0.413 -0.044 0.518 -0.574 -0.181 0.466" size="0.026"/>
    <geom name="obs_clutter31" class="obstacle" fromto="-0.850 -0.033 0.462 -0.943 0.026 0.408" size="0.041"/>
  </worldbody>
</mujoco>
