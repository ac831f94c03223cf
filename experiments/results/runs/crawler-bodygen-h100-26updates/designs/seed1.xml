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
        <geom name="1_geom" type="capsule" fromto="-0.00011083525634722693 -0.00012180151973802567 -0 0.372206763153899 0.40903364960774558 0" size="0.082418431101394962"/>
        <body name="11" pos="0.372206763153899 0.40903364960774558 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-0.00014099470488878257 -0.00014528502134661535 -0 0.39658054501473505 0.40864806230536765 0" size="0.082502585745542728"/>
          <body name="111" pos="0.39658054501473505 0.40864806230536765 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.0013319571133264564 -0.0012629833456842953 -0 0.42016493983177017 0.39840721306910964 0" size="0.075594887450236695"/>
          </body>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="0.0001439057450220713 -0.00017445882662271922 -0 -0.33018638131635647 0.40028929103850852 0" size="0.0799141285328204"/>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="0.00015803929772341586 0.00015872856417408759 -0 -0.39570983500377932 -0.39743566849834649 0" size="0.082471569693243735"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-0.00030722724769493583 0.00032144434321654605 -0 0.40254551758124146 -0.42117351401771402 0" size="0.082487526376303077"/>
        <body name="14" pos="0.40254551758124146 -0.42117351401771402 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-0.00033176625652595894 0.00035261808042247886 -0 0.38627472693766551 -0.41055245989978878 0" size="0.084921899614231355"/>
          <body name="114" pos="0.38627472693766551 -0.41055245989978878 0">
            <joint name="114_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="114_geom" type="capsule" fromto="-0.00036718579454900945 0.00035150126870286394 -0 0.43949039856927752 -0.42071734520549176 0" size="0.070463167521731498"/>
          </body>
        </body>
        <body name="24" pos="0.40254551758124146 -0.42117351401771402 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-0.0017597630109700134 0.002124045117816551 -0 0.34121397707683454 -0.41184743492325215 0" size="0.084288802773306165"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="139.92943169962757"/>
    <motor name="2_joint" joint="2_joint" gear="107.71859038038814"/>
    <motor name="3_joint" joint="3_joint" gear="147.39792411553319"/>
    <motor name="4_joint" joint="4_joint" gear="129.62722670708942"/>
    <motor name="11_joint" joint="11_joint" gear="178.68315792661562"/>
    <motor name="14_joint" joint="14_joint" gear="163.75616120072038"/>
    <motor name="24_joint" joint="24_joint" gear="150.3777595291175"/>
    <motor name="111_joint" joint="111_joint" gear="140.55664112894641"/>
    <motor name="114_joint" joint="114_joint" gear="112.58568851999682"/>
  </actuator>
</mujoco>