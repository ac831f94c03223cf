<mujoco model="sppo-crawler">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option timestep="0.01" integrator="Euler" iterations="4" ls_iterations="4"/>
  <default>
    <joint armature="1" damping="1"/>
    <geom contype="1" conaffinity="0" condim="3" density="5" friction="1 0.5 0.5" margin="0.01" rgba="0.8 0.6 0.4 1"/>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
  </default>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.2 0.3 0.4" rgb2="0.1 0.15 0.2" width="512" height="512"/>
    <material name="grid" texture="grid" texrepeat="40 40" reflectance="0.1"/>
  </asset>
  <worldbody>
    <light directional="true" pos="0 0 10" dir="0 0 -1" diffuse="0.8 0.8 0.8"/>
    <geom name="floor" type="plane" pos="0 0 0" size="200 200 0.125" conaffinity="1" condim="3" material="grid"/>
    <body name="0" pos="0 0 0">
      <joint name="0_joint" type="free" armature="0" damping="0" limited="false"/>
      <geom name="0_geom" type="sphere" pos="0 0 0" size="0.25"/>
      <body name="1" pos="0 0 0">
        <joint name="1_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="1_geom" type="capsule" fromto="-2.7139453585601619e-08 -3.1693459912445161e-08 -0 0.35823347147745443 0.41834512739012031 0" size="0.083626233723785609"/>
        <body name="11" pos="0.35823347147745443 0.41834512739012031 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-1.2302374582913388e-05 -1.2454650659791181e-05 -0 0.39997000207931688 0.40492074247296672 0" size="0.082623747170048528"/>
        </body>
        <body name="21" pos="0.35823347147745443 0.41834512739012031 0">
          <joint name="21_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="21_geom" type="capsule" fromto="-0.00019876433595308348 -0.00019032865450815197 -0 0.41701479437324585 0.39931642838475856 0" size="0.08020786133794873"/>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="4.1370779171027375e-06 -4.2826856423409679e-06 -0 -0.36636603600686357 0.37926057804267455 0" size="0.082814399105242492"/>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="0.00035475459119335706 0.00035898147376068809 -0 -0.40057456521901114 -0.40534739040203349 0" size="0.083508373716449175"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-0.00013912179559441343 0.000149979341980002 -0 0.39610600192092582 -0.42701948511089682 0" size="0.083620736007562257"/>
        <body name="14" pos="0.39610600192092582 -0.42701948511089682 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-9.2403633441159803e-07 1.0368153545530729e-06 -0 0.37536601540370906 -0.42117959419398132 0" size="0.08604354974763545"/>
          <body name="114" pos="0.37536601540370906 -0.42117959419398132 0">
            <joint name="114_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="114_geom" type="capsule" fromto="-0.0010273134931700879 0.00094112481536851326 -0 0.46033160466277201 -0.42171109337781748 0" size="0.071165207112274045"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="148.5425297057364"/>
    <motor name="2_joint" joint="2_joint" gear="107.5375055385044"/>
    <motor name="3_joint" joint="3_joint" gear="157.39530298031701"/>
    <motor name="4_joint" joint="4_joint" gear="144.25331157607059"/>
    <motor name="11_joint" joint="11_joint" gear="169.26538308791629"/>
    <motor name="14_joint" joint="14_joint" gear="159.17481700720751"/>
    <motor name="21_joint" joint="21_joint" gear="140.47085639736011"/>
    <motor name="114_joint" joint="114_joint" gear="116.7637831087782"/>
  </actuator>
</mujoco>