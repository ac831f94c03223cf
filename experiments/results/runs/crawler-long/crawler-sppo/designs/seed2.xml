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
        <geom name="1_geom" type="capsule" fromto="-1.2219715105286545e-05 -1.1817499762845896e-05 -0 0.40248114323422446 0.38923336376825124 0" size="0.085763801700800696"/>
        <body name="11" pos="0.40248114323422446 0.38923336376825124 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-0.00022950663713023381 -0.00020573644177324332 -0 0.38169927584101615 0.34216636094228825 0" size="0.079362401907966229"/>
        </body>
        <body name="21" pos="0.40248114323422446 0.38923336376825124 0">
          <joint name="21_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="21_geom" type="capsule" fromto="-5.8375282590062567e-06 -6.6695410016049978e-06 -0 0.34382532121104004 0.39283014581884224 0" size="0.08055249832998429"/>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="0.0010451949798178104 -0.00096975928455728653 -0 -0.44046053932371082 0.40867082768110308 0" size="0.076186291787487828"/>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="3.1023171460158799e-05 2.7793061453659954e-05 -0 -0.42910687639139378 -0.38442858110268213 0" size="0.076661234801453954"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-0.00028010993904076058 0.0003075696080013558 -0 0.41032681483116162 -0.45055187267632268 0" size="0.081630957292096837"/>
        <body name="14" pos="0.41032681483116162 -0.45055187267632268 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-1.2854027235934567e-07 1.4092146940550837e-07 -0 0.40937480409483229 -0.44880641585509673 0" size="0.078466160480527417"/>
        </body>
        <body name="24" pos="0.41032681483116162 -0.45055187267632268 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-0.00010184949174665579 0.00010948013230519736 -0 0.40418921941424513 -0.43447137986585943 0" size="0.077013537415981631"/>
          <body name="124" pos="0.40418921941424513 -0.43447137986585943 0">
            <joint name="124_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="124_geom" type="capsule" fromto="-2.5711131096620615e-06 2.4857894537391728e-06 -0 0.43957983939003076 -0.42499216573778781 0" size="0.079533146644327771"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="124.19856069220239"/>
    <motor name="2_joint" joint="2_joint" gear="186.71859406463716"/>
    <motor name="3_joint" joint="3_joint" gear="150.88769401222868"/>
    <motor name="4_joint" joint="4_joint" gear="150.84657957401629"/>
    <motor name="11_joint" joint="11_joint" gear="155.01410175773313"/>
    <motor name="14_joint" joint="14_joint" gear="152.02454489996902"/>
    <motor name="21_joint" joint="21_joint" gear="166.2461710787255"/>
    <motor name="24_joint" joint="24_joint" gear="137.0188770393716"/>
    <motor name="124_joint" joint="124_joint" gear="160.47924913984033"/>
  </actuator>
</mujoco>