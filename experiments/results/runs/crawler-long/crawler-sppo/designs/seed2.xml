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
        <geom name="1_geom" type="capsule" fromto="-2.3768567922575382e-05 -2.5005322872089767e-05 -0 0.40276707239368559 0.42372433712696345 0" size="0.086231787454532222"/>
        <body name="11" pos="0.40276707239368559 0.42372433712696345 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-0.00045324864686205129 -0.00039750869233340472 -0 0.41345975442527894 0.36261298837171219 0" size="0.080630960321922518"/>
          <body name="111" pos="0.41345975442527894 0.36261298837171219 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.00053535017933569948 -0.00053601439905611803 -0 0.37554198855127696 0.3760079310395199 0" size="0.079790879518919083"/>
          </body>
          <body name="211" pos="0.41345975442527894 0.36261298837171219 0">
            <joint name="211_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="211_geom" type="capsule" fromto="-5.4729307425593558e-05 -4.7663674202071573e-05 -0 0.40366570949404157 0.3515518790372012 0" size="0.076651814588034578"/>
          </body>
        </body>
        <body name="21" pos="0.40276707239368559 0.42372433712696345 0">
          <joint name="21_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="21_geom" type="capsule" fromto="-7.5724611232085002e-05 -9.1218635245059984e-05 -0 0.33609825997660869 0.40486737514362359 0" size="0.081266520076539228"/>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="0.0012494485532327331 -0.0011371051193849412 -0 -0.45397780780551411 0.41315865947995323 0" size="0.07582215742767047"/>
        <body name="12" pos="-0.45397780780551411 0.41315865947995323 0">
          <joint name="12_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="12_geom" type="capsule" fromto="0.0015409386830418674 -0.0013228050268567718 -0 -0.37402039204635046 0.32107445947763935 0" size="0.078292785750268268"/>
        </body>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="4.1770701832129984e-05 3.7805525604914174e-05 -0 -0.4290849123558575 -0.38835307833573302 0" size="0.075750019697862311"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-0.00014958756739623402 0.00016013060176986045 -0 0.41525032067323897 -0.4445174481539656 0" size="0.082393958878617543"/>
        <body name="14" pos="0.41525032067323897 -0.4445174481539656 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-8.7548307754798577e-06 9.1035995204814234e-06 -0 0.42017940376941487 -0.43691821312922607 0" size="0.08139517206839289"/>
        </body>
        <body name="24" pos="0.41525032067323897 -0.4445174481539656 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-1.1732228471652225e-06 1.2530934727399838e-06 -0 0.39367296655610162 -0.42047342154782069 0" size="0.077911269492909885"/>
          <body name="124" pos="0.39367296655610162 -0.42047342154782069 0">
            <joint name="124_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="124_geom" type="capsule" fromto="-1.9912117691406278e-05 1.8665903933889429e-05 -0 0.44141928704558864 -0.41379275345057548 0" size="0.079059889504997788"/>
          </body>
          <body name="224" pos="0.39367296655610162 -0.42047342154782069 0">
            <joint name="224_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="224_geom" type="capsule" fromto="-5.6541708020834052e-05 4.670595716582946e-05 -0 0.44703762901689503 -0.36927289753404002 0" size="0.076603131856379417"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="127.73553696946865"/>
    <motor name="2_joint" joint="2_joint" gear="173.50623248236329"/>
    <motor name="3_joint" joint="3_joint" gear="149.97944914370541"/>
    <motor name="4_joint" joint="4_joint" gear="153.80772389252633"/>
    <motor name="11_joint" joint="11_joint" gear="151.64386330873739"/>
    <motor name="12_joint" joint="12_joint" gear="145.66930441315151"/>
    <motor name="14_joint" joint="14_joint" gear="161.9369382302848"/>
    <motor name="21_joint" joint="21_joint" gear="161.72556908098633"/>
    <motor name="24_joint" joint="24_joint" gear="146.58884108404649"/>
    <motor name="111_joint" joint="111_joint" gear="154.57876801616348"/>
    <motor name="124_joint" joint="124_joint" gear="167.36143560121141"/>
    <motor name="224_joint" joint="224_joint" gear="183.59521625063846"/>
    <motor name="211_joint" joint="211_joint" gear="138.28499049422192"/>
  </actuator>
</mujoco>