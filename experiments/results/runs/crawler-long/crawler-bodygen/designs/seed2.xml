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
        <geom name="1_geom" type="capsule" fromto="-2.6905869166577919e-06 -2.4455263319562117e-06 -0 0.4227149307760476 0.38421375192294249 0" size="0.086887848288177125"/>
        <body name="11" pos="0.4227149307760476 0.38421375192294249 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-0.0003463521932694378 -0.00032829608709288157 -0 0.37240599895545201 0.35299165024164103 0" size="0.082321600679230833"/>
          <body name="111" pos="0.37240599895545201 0.35299165024164103 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.00030492907984960973 -0.00029450296605975485 -0 0.37291155338287196 0.36016098760856496 0" size="0.080329915287987247"/>
          </body>
          <body name="211" pos="0.37240599895545201 0.35299165024164103 0">
            <joint name="211_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="211_geom" type="capsule" fromto="-0.00063006931283140675 -0.00053500300580827198 -0 0.38618559806073249 0.32791702683295365 0" size="0.07652761114585177"/>
          </body>
        </body>
        <body name="21" pos="0.4227149307760476 0.38421375192294249 0">
          <joint name="21_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="21_geom" type="capsule" fromto="-7.2476251105158221e-05 -8.8743023128306549e-05 -0 0.32411701039422258 0.39686273656675053 0" size="0.080373595371965742"/>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="0.0013330266349339283 -0.0012295757710349448 -0 -0.4495563222561389 0.41466805469278856 0" size="0.075625288864948792"/>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="8.2865413959633337e-05 7.4615586758382865e-05 -0 -0.43279146424823273 -0.38970406959690823 0" size="0.077914590892046623"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-4.1736561828672305e-05 4.4763956527796082e-05 -0 0.40942621502021836 -0.43912427108249341 0" size="0.084084085071246262"/>
        <body name="14" pos="0.40942621502021836 -0.43912427108249341 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-4.4432607462779284e-06 4.9181565737285835e-06 -0 0.40350683780900876 -0.44663365943068095 0" size="0.079177593443382766"/>
        </body>
        <body name="24" pos="0.40942621502021836 -0.43912427108249341 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-6.2866453525152997e-05 6.7455610891349358e-05 -0 0.38666355842431499 -0.4148894216292861 0" size="0.078481937138475483"/>
          <body name="124" pos="0.38666355842431499 -0.4148894216292861 0">
            <joint name="124_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="124_geom" type="capsule" fromto="-3.037488781539213e-05 3.024060343490566e-05 -0 0.43019813387948247 -0.42829627039786106 0" size="0.08002607520892574"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="125.46892384102733"/>
    <motor name="2_joint" joint="2_joint" gear="176.3278774123537"/>
    <motor name="3_joint" joint="3_joint" gear="145.7636761072996"/>
    <motor name="4_joint" joint="4_joint" gear="145.81420056790455"/>
    <motor name="11_joint" joint="11_joint" gear="160.42179084182516"/>
    <motor name="14_joint" joint="14_joint" gear="136.12941990858758"/>
    <motor name="21_joint" joint="21_joint" gear="165.52746199778181"/>
    <motor name="24_joint" joint="24_joint" gear="138.00887621800774"/>
    <motor name="111_joint" joint="111_joint" gear="141.43703811126176"/>
    <motor name="124_joint" joint="124_joint" gear="145.72953701521016"/>
    <motor name="211_joint" joint="211_joint" gear="131.18161648829221"/>
  </actuator>
</mujoco>