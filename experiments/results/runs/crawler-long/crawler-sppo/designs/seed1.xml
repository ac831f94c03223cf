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
        <geom name="1_geom" type="capsule" fromto="-2.6120773756175716e-05 -2.9391672926659952e-05 -0 0.36592794972032661 0.41175023042187853 0" size="0.081369729566237448"/>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="1.1947566602093805e-05 -1.4768639430999438e-05 -0 -0.32520993760398953 0.40199887289261393 0" size="0.080458260250821173"/>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="0.00019884687689377133 0.00019626293627242661 -0 -0.3991022395003419 -0.39391605551382897 0" size="0.081843223905023021"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-8.3669178236082863e-05 8.8254499663285843e-05 -0 0.40077761805079648 -0.42274143122948465 0" size="0.08055144442545642"/>
        <body name="14" pos="0.40077761805079648 -0.42274143122948465 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-0.00027095732585524183 0.00029283047582236572 -0 0.38337049425270564 -0.41431824695616931 0" size="0.084402459802595614"/>
          <body name="114" pos="0.38337049425270564 -0.41431824695616931 0">
            <joint name="114_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="114_geom" type="capsule" fromto="-0.00023621636659311391 0.00022026874624717389 -0 0.4497756982431218 -0.41941009665563006 0" size="0.070663609398430582"/>
          </body>
        </body>
        <body name="24" pos="0.40077761805079648 -0.42274143122948465 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-0.0010547979289887606 0.0013017906622571356 -0 0.3496124640595637 -0.43147813302759908 0" size="0.083682863177402117"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="147.79498177917259"/>
    <motor name="2_joint" joint="2_joint" gear="109.81169795967016"/>
    <motor name="3_joint" joint="3_joint" gear="153.30293509811906"/>
    <motor name="4_joint" joint="4_joint" gear="132.83055740723566"/>
    <motor name="14_joint" joint="14_joint" gear="163.21223682873401"/>
    <motor name="24_joint" joint="24_joint" gear="150.63155646452387"/>
    <motor name="114_joint" joint="114_joint" gear="111.63634159116982"/>
  </actuator>
</mujoco>