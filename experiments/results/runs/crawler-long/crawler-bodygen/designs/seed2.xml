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
        <geom name="1_geom" type="capsule" fromto="-1.6824959395899303e-05 -2.0481810806844414e-05 -0 0.36117437710475842 0.43967447921107683 0" size="0.08731906051668506"/>
        <body name="11" pos="0.36117437710475842 0.43967447921107683 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-0.0013880771992087122 -0.0013323544137713707 -0 0.38318636176585086 0.36780377970819156 0" size="0.075904462927695537"/>
          <body name="111" pos="0.38318636176585086 0.36780377970819156 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.00055076506058511401 -0.0007631240254518893 -0 0.30177100603468054 0.41812511607980529 0" size="0.078474278307414602"/>
          </body>
          <body name="211" pos="0.38318636176585086 0.36780377970819156 0">
            <joint name="211_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="211_geom" type="capsule" fromto="-0.00052810506678145543 -0.00065850246861635128 -0 0.32347367963012741 0.40334439104520525 0" size="0.074509612807907633"/>
          </body>
        </body>
        <body name="21" pos="0.36117437710475842 0.43967447921107683 0">
          <joint name="21_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="21_geom" type="capsule" fromto="-7.2789086234292545e-05 -8.2965814299407013e-05 -0 0.36588851711776882 0.41704382258307171 0" size="0.072108374972353548"/>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="0.0013713690732706303 -0.0014824991691844602 -0 -0.41474412995953591 0.44835328437351007 0" size="0.073461280127622236"/>
        <body name="12" pos="-0.41474412995953591 0.44835328437351007 0">
          <joint name="12_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="12_geom" type="capsule" fromto="0.00055602400225566626 -0.00070047848152812741 -0 -0.28129992168176982 0.35438135978709773 0" size="0.074647228931229853"/>
        </body>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="1.1109357423640591e-06 9.570180759438246e-07 -0 -0.41761129177773382 -0.35975217981470875 0" size="0.069380539568076161"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-7.0737370387296788e-08 7.2554914008995459e-08 -0 0.40375190830532282 -0.41412601044781344 0" size="0.084605477455767991"/>
        <body name="14" pos="0.40375190830532282 -0.41412601044781344 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-5.8242699043413333e-05 6.6231141180068731e-05 -0 0.37843427079015024 -0.43033949366591567 0" size="0.075288296366623625"/>
        </body>
        <body name="24" pos="0.40375190830532282 -0.41412601044781344 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-1.7385228669602331e-06 1.7175199225199752e-06 -0 0.43434904331704161 -0.42910171007924675 0" size="0.076986526766034763"/>
          <body name="124" pos="0.43434904331704161 -0.42910171007924675 0">
            <joint name="124_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="124_geom" type="capsule" fromto="-0.00050413381687365295 0.00055254350029140429 -0 0.37757426671741445 -0.41383101067446704 0" size="0.079684969308258136"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="112.49827187410781"/>
    <motor name="2_joint" joint="2_joint" gear="162.34841520439653"/>
    <motor name="3_joint" joint="3_joint" gear="134.00362007905062"/>
    <motor name="4_joint" joint="4_joint" gear="137.42549499056673"/>
    <motor name="11_joint" joint="11_joint" gear="159.84099918712005"/>
    <motor name="14_joint" joint="14_joint" gear="134.68152314026173"/>
    <motor name="21_joint" joint="21_joint" gear="165.77646695092673"/>
    <motor name="12_joint" joint="12_joint" gear="145.64021392349153"/>
    <motor name="24_joint" joint="24_joint" gear="142.90706996740712"/>
    <motor name="111_joint" joint="111_joint" gear="121.51735567616551"/>
    <motor name="211_joint" joint="211_joint" gear="111.85212072455217"/>
    <motor name="124_joint" joint="124_joint" gear="138.06108667299247"/>
  </actuator>
</mujoco>