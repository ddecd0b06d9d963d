<!--
  The benchmark's three-link pendulum without muscles, for MuJoCo: the twin of
  three_link_pendulum.nmcb beside it (models/three_link_pendulum.nmcb at 20 degrees per
  joint). Same frame (+Y up, gravity -9.80665 along Y), links of 0.24 m with mass 0.1676 kg
  and centre of mass at half length, inertia about it 0.00034851 0.0000268 0.00034851 kg m2,
  one hinge about Z per link (relative angles), the base fixed to the world. No contacts, no
  damping, no armature: the same equations of motion as Sinew's. The keyframe "start" is
  the twin's initial state. The integrator is RK4; sinew_bench sets the time step.
-->
<mujoco model="three_link_pendulum">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="0 -9.80665 0" integrator="RK4" timestep="0.001">
    <flag contact="disable"/>
  </option>
  <worldbody>
    <body name="link1" pos="0 0 0">
      <joint name="link1rz" type="hinge" axis="0 0 1"/>
      <inertial pos="0 0.12 0" mass="0.1676" diaginertia="0.00034851 0.0000268 0.00034851"/>
      <body name="link2" pos="0 0.24 0">
        <joint name="link2rz" type="hinge" axis="0 0 1"/>
        <inertial pos="0 0.12 0" mass="0.1676" diaginertia="0.00034851 0.0000268 0.00034851"/>
        <body name="link3" pos="0 0.24 0">
          <joint name="link3rz" type="hinge" axis="0 0 1"/>
          <inertial pos="0 0.12 0" mass="0.1676" diaginertia="0.00034851 0.0000268 0.00034851"/>
        </body>
      </body>
    </body>
  </worldbody>
  <keyframe>
    <key name="start" qpos="0.3490658503988659 0.3490658503988659 0.3490658503988659"
         qvel="0 0 0"/>
  </keyframe>
</mujoco>
