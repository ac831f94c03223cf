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
        <geom name="1_geom" type="capsule" fromto="-7.9959420172663709e-05 -9.2379689599628341e-05 -0 0.38041262847879265 0.43950294365271025 0" size="0.082931395584737055"/>
        <body name="11" pos="0.38041262847879265 0.43950294365271025 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-0.00059941656882035168 -0.00056463433125752288 -0 0.38712633191092793 0.3646626217905159 0" size="0.081177229476757956"/>
          <body name="111" pos="0.38712633191092793 0.3646626217905159 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.0013660180837818917 -0.0016539762401864212 -0 0.35306043930814324 0.42748597906459862 0" size="0.07956150137009213"/>
          </body>
          <body name="211" pos="0.38712633191092793 0.3646626217905159 0">
            <joint name="211_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="211_geom" type="capsule" fromto="-4.0756538163734475e-06 -4.2425652345097568e-06 -0 0.40731956243267964 0.42400063714201164 0" size="0.081667934425108724"/>
          </body>
        </body>
        <body name="21" pos="0.38041262847879265 0.43950294365271025 0">
          <joint name="21_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="21_geom" type="capsule" fromto="-4.1520591691213836e-05 -5.252517718133381e-05 -0 0.36613288199013372 0.46317245769196647 0" size="0.086381642539148512"/>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="0.0005142552181157965 -0.00056393975777732771 -0 -0.41712246478013121 0.45742256658759106 0" size="0.077824843107118319"/>
        <body name="12" pos="-0.41712246478013121 0.45742256658759106 0">
          <joint name="12_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="12_geom" type="capsule" fromto="0.00065293172768920559 -0.00081436722622798901 -0 -0.37606892850091428 0.46905089335710737 0" size="0.078694053099842287"/>
          <body name="112" pos="-0.37606892850091428 0.46905089335710737 0">
            <joint name="112_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="112_geom" type="capsule" fromto="0.00017617828145886075 -0.00017811175411113994 -0 -0.39589293342875659 0.40023766964525676 0" size="0.077216231465511903"/>
          </body>
          <body name="212" pos="-0.37606892850091428 0.46905089335710737 0">
            <joint name="212_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="212_geom" type="capsule" fromto="0.00044094588516269817 -0.00036904193324086959 -0 -0.43963093656714708 0.36794141005164538 0" size="0.07715856127749976"/>
          </body>
        </body>
        <body name="22" pos="-0.41712246478013121 0.45742256658759106 0">
          <joint name="22_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="22_geom" type="capsule" fromto="0.00028034630352051883 -0.00027220724342613982 -0 -0.45491810471710376 0.44171084731503663 0" size="0.084829972535896622"/>
          <body name="122" pos="-0.45491810471710376 0.44171084731503663 0">
            <joint name="122_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="122_geom" type="capsule" fromto="0.0010311750118300763 -0.0010087025733856818 -0 -0.39936026158303495 0.3906569873642054 0" size="0.076322728438738899"/>
          </body>
          <body name="222" pos="-0.45491810471710376 0.44171084731503663 0">
            <joint name="222_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="222_geom" type="capsule" fromto="8.1083493432972483e-05 -8.9062161554013923e-05 -0 -0.39856895054276287 0.43778839268928638 0" size="0.079357170653746451"/>
          </body>
        </body>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="7.6286553698977992e-05 6.6446840814921073e-05 -0 -0.42413069396430192 -0.36942479821244739 0" size="0.077291774090886708"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-4.9180212670850691e-05 4.970351899350992e-05 -0 0.38640729365581894 -0.39051889401112977 0" size="0.075657747002450731"/>
        <body name="14" pos="0.38640729365581894 -0.39051889401112977 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-0.00090439998864942368 0.00084817685224050675 -0 0.38671668023073436 -0.36267596269746138 0" size="0.085803596142705385"/>
          <body name="114" pos="0.38671668023073436 -0.36267596269746138 0">
            <joint name="114_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="114_geom" type="capsule" fromto="-7.8046250685176079e-06 9.1760482323885556e-06 -0 0.36613269070528021 -0.4304692666042414 0" size="0.077597235837889036"/>
          </body>
          <body name="214" pos="0.38671668023073436 -0.36267596269746138 0">
            <joint name="214_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="214_geom" type="capsule" fromto="-0.00038441462144604141 0.00041989329184228397 -0 0.40837240986801715 -0.44606220968397015 0" size="0.075997236788505229"/>
          </body>
        </body>
        <body name="24" pos="0.38640729365581894 -0.39051889401112977 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-1.8125914408171317e-05 2.2886044065966446e-05 -0 0.29326413621766945 -0.37027957835989211 0" size="0.082215730464884146"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="157.17842138298192"/>
    <motor name="2_joint" joint="2_joint" gear="145.51508819045893"/>
    <motor name="3_joint" joint="3_joint" gear="201.56831542828044"/>
    <motor name="4_joint" joint="4_joint" gear="182.36692754887045"/>
    <motor name="11_joint" joint="11_joint" gear="116.20725090580102"/>
    <motor name="12_joint" joint="12_joint" gear="128.47361251272559"/>
    <motor name="14_joint" joint="14_joint" gear="114.20535575317102"/>
    <motor name="22_joint" joint="22_joint" gear="96.531664101696563"/>
    <motor name="24_joint" joint="24_joint" gear="148.81228081446196"/>
    <motor name="111_joint" joint="111_joint" gear="157.71971699288329"/>
    <motor name="112_joint" joint="112_joint" gear="161.87299549498755"/>
    <motor name="114_joint" joint="114_joint" gear="135.72625356377978"/>
    <motor name="211_joint" joint="211_joint" gear="138.30843255602849"/>
    <motor name="212_joint" joint="212_joint" gear="175.58823224233052"/>
    <motor name="214_joint" joint="214_joint" gear="183.74230635255191"/>
    <motor name="122_joint" joint="122_joint" gear="153.47317898551361"/>
    <motor name="21_joint" joint="21_joint" gear="128.94773456025536"/>
    <motor name="222_joint" joint="222_joint" gear="170.80240186358978"/>
  </actuator>
</mujoco>