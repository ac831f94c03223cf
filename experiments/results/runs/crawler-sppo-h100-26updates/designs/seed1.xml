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
        <geom name="1_geom" type="capsule" fromto="-2.7087476990825636e-07 -3.0152039801913329e-07 -0 0.3744526004857518 0.41681658714838465 0" size="0.08296584794601583"/>
        <body name="11" pos="0.3744526004857518 0.41681658714838465 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-0.00018072998088898969 -0.00018572004442745559 -0 0.40687950456893007 0.41811369255650921 0" size="0.082236447202437141"/>
          <body name="111" pos="0.40687950456893007 0.41811369255650921 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.0018755892585200801 -0.0017633186087057267 -0 0.41902315929778844 0.39394090732394971 0" size="0.076840113006625438"/>
          </body>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="2.6779493143733903e-05 -3.2468182438698617e-05 -0 -0.3255020769081074 0.3946475297535883 0" size="0.08066728151663087"/>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="4.8884348696088437e-05 4.9501424256520417e-05 -0 -0.39787411486692653 -0.40289654840571137 0" size="0.081943737970275515"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-6.656921937972499e-05 6.7589088480207149e-05 -0 0.41254351891981522 -0.41886386323916963 0" size="0.081346221754154735"/>
        <body name="14" pos="0.41254351891981522 -0.41886386323916963 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-0.0004592008471864068 0.00048389251748197213 -0 0.38626821721944893 -0.40703823000073369 0" size="0.084238554555649853"/>
          <body name="114" pos="0.38626821721944893 -0.40703823000073369 0">
            <joint name="114_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="114_geom" type="capsule" fromto="-0.00045041987838886075 0.00042716597324743226 -0 0.44406384965677803 -0.42113808831251215 0" size="0.073072963297796278"/>
          </body>
        </body>
        <body name="24" pos="0.41254351891981522 -0.41886386323916963 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-0.0014801523812400105 0.0016925352191482395 -0 0.36732304030358742 -0.42002917429189912 0" size="0.083719159179964364"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="144.73750362135087"/>
    <motor name="2_joint" joint="2_joint" gear="106.48623870570917"/>
    <motor name="3_joint" joint="3_joint" gear="153.61996951377736"/>
    <motor name="4_joint" joint="4_joint" gear="130.36616951252694"/>
    <motor name="11_joint" joint="11_joint" gear="169.73038171510763"/>
    <motor name="14_joint" joint="14_joint" gear="157.39020908465656"/>
    <motor name="24_joint" joint="24_joint" gear="149.26744186905788"/>
    <motor name="111_joint" joint="111_joint" gear="136.7346333488546"/>
    <motor name="114_joint" joint="114_joint" gear="107.84162617731587"/>
  </actuator>
</mujoco>