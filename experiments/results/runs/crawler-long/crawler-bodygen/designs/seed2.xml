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
        <geom name="1_geom" type="capsule" fromto="-1.2209017209181267e-05 -1.1665242831469074e-05 -0 0.4080216914504029 0.3898489149230121 0" size="0.086724898098364284"/>
        <body name="11" pos="0.4080216914504029 0.3898489149230121 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-0.00020782353844608369 -0.00018874115738879584 -0 0.38085245211311469 0.34588253642326916 0" size="0.080905596275763991"/>
          <body name="111" pos="0.38085245211311469 0.34588253642326916 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.0008700845127680739 -0.00083860666292637535 -0 0.38054857532517228 0.36678111856002571 0" size="0.080061196122256206"/>
          </body>
        </body>
        <body name="21" pos="0.4080216914504029 0.3898489149230121 0">
          <joint name="21_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="21_geom" type="capsule" fromto="-7.8223089263529561e-07 -8.5161303132408674e-07 -0 0.35390843026622831 0.38529932012119117 0" size="0.081190423690226207"/>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="0.00082399530409190444 -0.00077347527931926881 -0 -0.44747238272648115 0.42003737703148425 0" size="0.076427839145619889"/>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="9.7368395427502893e-06 8.6313343067791344e-06 -0 -0.43904193039394135 -0.38919380968389328 0" size="0.077282104874714125"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-8.0971230096517301e-05 8.8017385140554114e-05 -0 0.40849732571777053 -0.44404495774276087 0" size="0.083123120075139112"/>
        <body name="14" pos="0.40849732571777053 -0.44404495774276087 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-8.0625694547389194e-09 8.779686609725653e-09 -0 0.40771633445083766 -0.44398025495959714 0" size="0.079452366431806323"/>
        </body>
        <body name="24" pos="0.40849732571777053 -0.44404495774276087 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-0.00038825302317724276 0.00039854556960910233 -0 0.41107534734209106 -0.42197291116499985 0" size="0.080511068726753038"/>
          <body name="124" pos="0.41107534734209106 -0.42197291116499985 0">
            <joint name="124_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="124_geom" type="capsule" fromto="-6.6585445186378742e-05 6.3277764066868353e-05 -0 0.43612756923676765 -0.41446261043947302 0" size="0.080997437939044348"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="129.7207212462194"/>
    <motor name="2_joint" joint="2_joint" gear="176.22582684005175"/>
    <motor name="3_joint" joint="3_joint" gear="156.76224019900522"/>
    <motor name="4_joint" joint="4_joint" gear="144.55035294452068"/>
    <motor name="11_joint" joint="11_joint" gear="158.50544153793481"/>
    <motor name="14_joint" joint="14_joint" gear="143.31133259074937"/>
    <motor name="21_joint" joint="21_joint" gear="170.86201647102109"/>
    <motor name="24_joint" joint="24_joint" gear="136.56047487328811"/>
    <motor name="111_joint" joint="111_joint" gear="148.63359447119959"/>
    <motor name="124_joint" joint="124_joint" gear="145.33220303521176"/>
  </actuator>
</mujoco>