<!-- A designed local minimum for the potential field: a square of capsules (0.7 m wide, 1.05 m tall, in the
     vertical plane through the base axis at shoulder_pan = 0) centred on the path of the TCP between
     start (pan -60 deg) and goal (pan +60 deg), symmetric about it. -->
<mujoco model="local minimum">
  <include file="../../mjcf/ur5/ur5_common.xml"/>
  <default>
    <default class="obstacle">
      <geom type="capsule" contype="1" conaffinity="1" rgba="0.8 0.35 0.3 0.9"/>
    </default>
  </default>
  <worldbody>
    <body name="ur5_mount">
      <include file="../../mjcf/ur5/ur5_arm.xml"/>
    </body>
    <geom name="obs_square00" class="obstacle" fromto="-0.2452 -0.0478 -0.3 -0.2452 -0.0478 0.75" size="0.03"/>
    <geom name="obs_square01" class="obstacle" fromto="-0.2943 -0.0573 -0.3 -0.2943 -0.0573 0.75" size="0.03"/>
    <geom name="obs_square02" class="obstacle" fromto="-0.3433 -0.0668 -0.3 -0.3433 -0.0668 0.75" size="0.03"/>
    <geom name="obs_square03" class="obstacle" fromto="-0.3924 -0.0764 -0.3 -0.3924 -0.0764 0.75" size="0.03"/>
    <geom name="obs_square04" class="obstacle" fromto="-0.4415 -0.0859 -0.3 -0.4415 -0.0859 0.75" size="0.03"/>
    <geom name="obs_square05" class="obstacle" fromto="-0.4905 -0.0955 -0.3 -0.4905 -0.0955 0.75" size="0.03"/>
    <geom name="obs_square06" class="obstacle" fromto="-0.5396 -0.1051 -0.3 -0.5396 -0.1051 0.75" size="0.03"/>
    <geom name="obs_square07" class="obstacle" fromto="-0.5886 -0.1146 -0.3 -0.5886 -0.1146 0.75" size="0.03"/>
    <geom name="obs_square08" class="obstacle" fromto="-0.6377 -0.1242 -0.3 -0.6377 -0.1242 0.75" size="0.03"/>
    <geom name="obs_square09" class="obstacle" fromto="-0.6867 -0.1337 -0.3 -0.6867 -0.1337 0.75" size="0.03"/>
    <geom name="obs_square10" class="obstacle" fromto="-0.7358 -0.1432 -0.3 -0.7358 -0.1432 0.75" size="0.03"/>
    <geom name="obs_square11" class="obstacle" fromto="-0.7848 -0.1528 -0.3 -0.7848 -0.1528 0.75" size="0.03"/>
    <geom name="obs_square12" class="obstacle" fromto="-0.8339 -0.1624 -0.3 -0.8339 -0.1624 0.75" size="0.03"/>
    <geom name="obs_square13" class="obstacle" fromto="-0.8829 -0.1719 -0.3 -0.8829 -0.1719 0.75" size="0.03"/>
    <geom name="obs_square14" class="obstacle" fromto="-0.9320 -0.1815 -0.3 -0.9320 -0.1815 0.75" size="0.03"/>
  </worldbody>
</mujoco>
