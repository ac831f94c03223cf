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
        <geom name="1_geom" type="capsule" fromto="-8.4175127839968822e-06 -8.1270464888931068e-06 -0 0.40459282872733893 0.39063139106734357 0" size="0.086096529702463079"/>
        <body name="11" pos="0.40459282872733893 0.39063139106734357 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-0.00063128865354726614 -0.00055936488240020121 -0 0.38193200969187124 0.33841785764041199 0" size="0.080291608875138865"/>
          <body name="111" pos="0.38193200969187124 0.33841785764041199 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.00061107208590430455 -0.00054762165004903487 -0 0.3749974315496627 0.33605971695708536 0" size="0.079331711163816432"/>
          </body>
        </body>
        <body name="21" pos="0.40459282872733893 0.39063139106734357 0">
          <joint name="21_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="21_geom" type="capsule" fromto="-1.5371495264738958e-05 -1.7183170819735013e-05 -0 0.3457431326421434 0.38649221859166616 0" size="0.080479180816699525"/>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="0.00076601048560993119 -0.00071030574404926962 -0 -0.44179079934974819 0.40966350766906001 0" size="0.077388716041932787"/>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="8.2379482858216781e-05 7.3353531876012133e-05 -0 -0.42618788535866281 -0.37949238753577186 0" size="0.077251747103985358"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-0.00021322407206731143 0.00023361661602304458 -0 0.40340007474615414 -0.44198086760058408 0" size="0.083253941531949482"/>
        <body name="14" pos="0.40340007474615414 -0.44198086760058408 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-0.00011215972984829685 0.00012592709883736054 -0 0.39632033306200931 -0.44496781349472136 0" size="0.078372297802126456"/>
        </body>
        <body name="24" pos="0.40340007474615414 -0.44198086760058408 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-0.00032168250101044727 0.00035815616050884579 -0 0.38913393784732508 -0.43325551332541851 0" size="0.077917460649138154"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="125.4006241386773"/>
    <motor name="2_joint" joint="2_joint" gear="174.32711371338894"/>
    <motor name="3_joint" joint="3_joint" gear="143.17296802539744"/>
    <motor name="4_joint" joint="4_joint" gear="141.1732303483692"/>
    <motor name="11_joint" joint="11_joint" gear="153.07891611837516"/>
    <motor name="14_joint" joint="14_joint" gear="139.99616021416446"/>
    <motor name="21_joint" joint="21_joint" gear="163.41206497950014"/>
    <motor name="24_joint" joint="24_joint" gear="130.34179812629077"/>
    <motor name="111_joint" joint="111_joint" gear="136.63004424375112"/>
  </actuator>
</mujoco>