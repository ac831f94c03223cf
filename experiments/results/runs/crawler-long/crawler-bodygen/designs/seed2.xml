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
        <geom name="1_geom" type="capsule" fromto="-5.3024806037930114e-06 -4.8711533947966076e-06 -0 0.41484894780032588 0.38110330077583476 0" size="0.087548570942668297"/>
        <body name="11" pos="0.41484894780032588 0.38110330077583476 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-0.00062582958175360986 -0.00055984025775603497 -0 0.37478001138232331 0.33526209736869683 0" size="0.081944804613699795"/>
          <body name="111" pos="0.37478001138232331 0.33526209736869683 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.00064413782057567395 -0.00064927255052395867 -0 0.35989662900339536 0.36276553677468393 0" size="0.080420714201695012"/>
          </body>
          <body name="211" pos="0.37478001138232331 0.33526209736869683 0">
            <joint name="211_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="211_geom" type="capsule" fromto="-0.00067054689824479772 -0.00059316957206817544 -0 0.38256099677827038 0.33841561767406447 0" size="0.076959039141594326"/>
          </body>
        </body>
        <body name="21" pos="0.41484894780032588 0.38110330077583476 0">
          <joint name="21_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="21_geom" type="capsule" fromto="-2.245643791789971e-05 -2.5669739417214446e-05 -0 0.35021828183365489 0.4003311685798876 0" size="0.079893498111977351"/>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="0.0012273934725214434 -0.0011946921054529216 -0 -0.44301914809847243 0.43121581680765941 0" size="0.074799742507809575"/>
        <body name="12" pos="-0.44301914809847243 0.43121581680765941 0">
          <joint name="12_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="12_geom" type="capsule" fromto="0.00084468325774060419 -0.00078417121797992194 -0 -0.36615063909745876 0.33992007062291618 0" size="0.07906252275472099"/>
        </body>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="0.00038415428061549693 0.00034379385204235828 -0 -0.43358452093998467 -0.38803079950343422 0" size="0.076643791788173321"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-0.00014501516911572112 0.00016028627948157809 -0 0.38708544329186267 -0.42784824460135595 0" size="0.084715044868840114"/>
        <body name="14" pos="0.38708544329186267 -0.42784824460135595 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-5.0404654937232628e-05 5.386833763834768e-05 -0 0.41511018853365755 -0.44363552971238601 0" size="0.080114822393406726"/>
        </body>
        <body name="24" pos="0.38708544329186267 -0.42784824460135595 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-9.2869661456956721e-05 9.429107846766571e-05 -0 0.40458917048538479 -0.41078161180857309 0" size="0.080285299160795867"/>
          <body name="124" pos="0.40458917048538479 -0.41078161180857309 0">
            <joint name="124_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="124_geom" type="capsule" fromto="-2.2655323330101468e-07 2.2866394733471029e-07 -0 0.42967171473167987 -0.43367480974362005 0" size="0.079237357838505496"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="131.36185257793989"/>
    <motor name="2_joint" joint="2_joint" gear="166.9839951217449"/>
    <motor name="3_joint" joint="3_joint" gear="143.54766692093727"/>
    <motor name="4_joint" joint="4_joint" gear="150.52949559270778"/>
    <motor name="11_joint" joint="11_joint" gear="158.27695872175107"/>
    <motor name="12_joint" joint="12_joint" gear="132.39311727906028"/>
    <motor name="14_joint" joint="14_joint" gear="133.20305602156213"/>
    <motor name="21_joint" joint="21_joint" gear="159.78802595725645"/>
    <motor name="24_joint" joint="24_joint" gear="139.4723128384548"/>
    <motor name="111_joint" joint="111_joint" gear="143.7426565928825"/>
    <motor name="211_joint" joint="211_joint" gear="132.30233607991408"/>
    <motor name="124_joint" joint="124_joint" gear="150.23317039384472"/>
  </actuator>
</mujoco>