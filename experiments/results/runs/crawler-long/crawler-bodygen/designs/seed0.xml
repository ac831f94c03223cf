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
        <geom name="1_geom" type="capsule" fromto="-0.00021365261264614767 -0.00025609200152829716 -0 0.36984624916685571 0.44331152815687869 0" size="0.084277471395505676"/>
        <body name="11" pos="0.36984624916685571 0.44331152815687869 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-0.00051333020106594362 -0.00049067367929895027 -0 0.37955855304068264 0.36280622364148174 0" size="0.081879034365811509"/>
          <body name="111" pos="0.37955855304068264 0.36280622364148174 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.00026547316155186006 -0.00034339653473587861 -0 0.33664156389647792 0.435454739810053 0" size="0.079296861660684601"/>
          </body>
          <body name="211" pos="0.37955855304068264 0.36280622364148174 0">
            <joint name="211_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="211_geom" type="capsule" fromto="-1.4171220430489464e-05 -1.4860117810610717e-05 -0 0.394278545005188 0.41344538091917227 0" size="0.082777166245411454"/>
          </body>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="0.00014671176507068302 -0.00016401215759519276 -0 -0.41374607763528548 0.46253541327662373 0" size="0.077857865764069584"/>
        <body name="12" pos="-0.41374607763528548 0.46253541327662373 0">
          <joint name="12_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="12_geom" type="capsule" fromto="0.00045110920682584664 -0.00056320125858924544 -0 -0.38078183129735088 0.47539886880956095 0" size="0.078241397430406784"/>
        </body>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="8.8280974060021228e-05 7.1429400569554181e-05 -0 -0.39885634583325658 -0.32272038227469307 0" size="0.079919505990190737"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-0.00018191703722688691 0.00018056868327163457 -0 0.37706637705484281 -0.37427159241759922 0" size="0.077646206111983584"/>
        <body name="14" pos="0.37706637705484281 -0.37427159241759922 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-0.00084702880795937475 0.00086972475848465334 -0 0.37751199256316359 -0.38762734333447274 0" size="0.083094610920880552"/>
          <body name="114" pos="0.37751199256316359 -0.38762734333447274 0">
            <joint name="114_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="114_geom" type="capsule" fromto="-1.8687395431698124e-05 2.2484084762957284e-05 -0 0.36467328699581147 -0.43876339672740577 0" size="0.080262731863295134"/>
          </body>
          <body name="214" pos="0.37751199256316359 -0.38762734333447274 0">
            <joint name="214_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="214_geom" type="capsule" fromto="-0.0004535948308320712 0.00048120373411445378 -0 0.39825920242050994 -0.42249999850889708 0" size="0.080173556750266911"/>
          </body>
        </body>
        <body name="24" pos="0.37706637705484281 -0.37427159241759922 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-0.00021110089867754222 0.00025212637642258758 -0 0.30823593721813558 -0.36813869775484898 0" size="0.082777881812313714"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="167.69815416881275"/>
    <motor name="2_joint" joint="2_joint" gear="152.21674029495136"/>
    <motor name="3_joint" joint="3_joint" gear="206.29604067946931"/>
    <motor name="4_joint" joint="4_joint" gear="197.51768412792009"/>
    <motor name="11_joint" joint="11_joint" gear="134.01105482364252"/>
    <motor name="14_joint" joint="14_joint" gear="129.18540984939551"/>
    <motor name="24_joint" joint="24_joint" gear="160.99826757265026"/>
    <motor name="111_joint" joint="111_joint" gear="168.98707874341397"/>
    <motor name="114_joint" joint="114_joint" gear="145.60896195781942"/>
    <motor name="211_joint" joint="211_joint" gear="143.90077445261934"/>
    <motor name="214_joint" joint="214_joint" gear="172.28732604572966"/>
    <motor name="12_joint" joint="12_joint" gear="129.28666693807605"/>
  </actuator>
</mujoco>