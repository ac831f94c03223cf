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
        <geom name="1_geom" type="capsule" fromto="-2.9737000904788854e-05 -4.129117423746462e-05 -0 0.31544786783457046 0.43801366907502692 0" size="0.079978982023317324"/>
        <body name="11" pos="0.31544786783457046 0.43801366907502692 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-0.00086899261696820565 -0.00093422835006400735 -0 0.37586382469588675 0.40408011982825975 0" size="0.080339366477029092"/>
          <body name="111" pos="0.37586382469588675 0.40408011982825975 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.0013814362898694301 -0.0013731267556216645 -0 0.41977050238729818 0.41724552357259026 0" size="0.073776909198836671"/>
          </body>
        </body>
        <body name="21" pos="0.31544786783457046 0.43801366907502692 0">
          <joint name="21_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="21_geom" type="capsule" fromto="-0.00014655234570405925 -0.00015472968563659458 -0 0.38240876481787056 0.4037464407729956 0" size="0.076692755281584674"/>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="0.00066718226393820809 -0.00058974185406011415 -0 -0.42999325170987618 0.38008357116670266 0" size="0.080350240185643504"/>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="0.00053702273197406899 0.00051528669611998273 -0 -0.42306118276810745 -0.40593774927150877 0" size="0.081425870146146551"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-3.6805390712499115e-05 3.632651209094951e-05 -0 0.40150432729616548 -0.39628031431655336 0" size="0.081971226144374035"/>
        <body name="14" pos="0.40150432729616548 -0.39628031431655336 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-1.7228568826924262e-05 1.9773429575311258e-05 -0 0.36986981237687744 -0.42450390166119423 0" size="0.084349138112306432"/>
          <body name="114" pos="0.36986981237687744 -0.42450390166119423 0">
            <joint name="114_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="114_geom" type="capsule" fromto="-0.00010390889427268551 9.6498234444052913e-05 -0 0.42620722347920648 -0.39581062680845686 0" size="0.070398238025453086"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="142.30244664250108"/>
    <motor name="2_joint" joint="2_joint" gear="96.049916258131901"/>
    <motor name="3_joint" joint="3_joint" gear="126.66851802424588"/>
    <motor name="4_joint" joint="4_joint" gear="138.01798017802156"/>
    <motor name="14_joint" joint="14_joint" gear="153.37232653258206"/>
    <motor name="11_joint" joint="11_joint" gear="151.80357120266893"/>
    <motor name="21_joint" joint="21_joint" gear="150.12350231126965"/>
    <motor name="114_joint" joint="114_joint" gear="110.25823519060418"/>
    <motor name="111_joint" joint="111_joint" gear="165.88934805966483"/>
  </actuator>
</mujoco>