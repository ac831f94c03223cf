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
        <geom name="1_geom" type="capsule" fromto="-2.8736890040194283e-05 -3.2169935485205748e-05 -0 0.35917691952312558 0.40208590117693088 0" size="0.081712090393008918"/>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="2.581182678646545e-05 -3.1249582630623534e-05 -0 -0.32366747157239184 0.39185422563931127 0" size="0.080387252106702861"/>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="0.00030762918410936997 0.00031458968499057429 -0 -0.39257767377734348 -0.4014602420947137 0" size="0.080914751069170426"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-2.0828394877823583e-05 2.3273669797207385e-05 -0 0.39437174381533258 -0.44067139099035546 0" size="0.082870132593079071"/>
        <body name="14" pos="0.39437174381533258 -0.44067139099035546 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-0.00017093340973997026 0.00018346096211589762 -0 0.37689640793932866 -0.40451879900928661 0" size="0.083818062059321116"/>
          <body name="114" pos="0.37689640793932866 -0.40451879900928661 0">
            <joint name="114_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="114_geom" type="capsule" fromto="-1.3080543541274793e-05 1.1990340804367178e-05 -0 0.4472045815901966 -0.40993215042028042 0" size="0.071853607614947287"/>
          </body>
        </body>
        <body name="24" pos="0.39437174381533258 -0.44067139099035546 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-0.00038214341252608219 0.00045598077762087647 -0 0.36491647268863603 -0.43542526582706631 0" size="0.084952488865869674"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="144.58132052206554"/>
    <motor name="2_joint" joint="2_joint" gear="111.98601893673199"/>
    <motor name="3_joint" joint="3_joint" gear="155.95115860447243"/>
    <motor name="4_joint" joint="4_joint" gear="136.64701173582986"/>
    <motor name="14_joint" joint="14_joint" gear="167.05640436454664"/>
    <motor name="24_joint" joint="24_joint" gear="158.41218626789797"/>
    <motor name="114_joint" joint="114_joint" gear="113.11440948690078"/>
  </actuator>
</mujoco>