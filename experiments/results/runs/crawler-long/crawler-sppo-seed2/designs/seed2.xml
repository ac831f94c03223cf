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
        <geom name="1_geom" type="capsule" fromto="-5.8718992905517031e-05 -6.0949295345471429e-05 -0 0.41429686203953309 0.43003295110630257 0" size="0.087898937029278257"/>
        <body name="11" pos="0.41429686203953309 0.43003295110630257 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-0.0005904356455970212 -0.00050499985578530526 -0 0.40899589943864589 0.3498143646534938 0" size="0.080708533661399171"/>
          <body name="111" pos="0.40899589943864589 0.3498143646534938 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.00031271264926735671 -0.00030452542619436663 -0 0.37118739444700855 0.36146922664234959 0" size="0.079173380874047766"/>
          </body>
          <body name="211" pos="0.40899589943864589 0.3498143646534938 0">
            <joint name="211_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="211_geom" type="capsule" fromto="-0.00021002610743565286 -0.00018944349593205283 -0 0.39515151263421933 0.35642656472696033 0" size="0.076890595245811308"/>
          </body>
        </body>
        <body name="21" pos="0.41429686203953309 0.43003295110630257 0">
          <joint name="21_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="21_geom" type="capsule" fromto="-4.441306600511918e-05 -5.5875782060418686e-05 -0 0.32511199932960921 0.40902123752668595 0" size="0.080338700800434384"/>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="0.0012170039213493279 -0.0011000798278377958 -0 -0.45384950014295888 0.41024574467104413 0" size="0.077128666584822508"/>
        <body name="12" pos="-0.45384950014295888 0.41024574467104413 0">
          <joint name="12_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="12_geom" type="capsule" fromto="0.0016148983337287296 -0.0014182493371697477 -0 -0.37391415198173988 0.32838197125514601 0" size="0.080107121089682071"/>
        </body>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="0.00010514799518447041 9.7247433469070018e-05 -0 -0.42718341592265474 -0.39508590483486417 0" size="0.076502111580143875"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-0.00051058978722725949 0.00055412933417113954 -0 0.41587015503170732 -0.4513326703238561 0" size="0.082748511354971813"/>
        <body name="14" pos="0.41587015503170732 -0.4513326703238561 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-2.7036216542839564e-05 2.8650522318595871e-05 -0 0.41601270258179723 -0.44085240999802033 0" size="0.081599357052443061"/>
        </body>
        <body name="24" pos="0.41587015503170732 -0.4513326703238561 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-2.9273719621815729e-05 3.2167470333642196e-05 -0 0.39321008418733661 -0.43207948567489085 0" size="0.078890367834789185"/>
          <body name="124" pos="0.39321008418733661 -0.43207948567489085 0">
            <joint name="124_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="124_geom" type="capsule" fromto="-0.00020868541728856008 0.00019614316816894169 -0 0.44299459924277218 -0.41637008137018133 0" size="0.078937927288759424"/>
          </body>
          <body name="224" pos="0.39321008418733661 -0.43207948567489085 0">
            <joint name="224_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="224_geom" type="capsule" fromto="-8.5023127136048463e-05 7.2487892884410328e-05 -0 0.45032625561566453 -0.38393320123208768 0" size="0.076044075564431102"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="129.127366915756"/>
    <motor name="2_joint" joint="2_joint" gear="168.63756475789023"/>
    <motor name="3_joint" joint="3_joint" gear="150.29755228012371"/>
    <motor name="4_joint" joint="4_joint" gear="154.52341921623685"/>
    <motor name="11_joint" joint="11_joint" gear="148.19564939180961"/>
    <motor name="12_joint" joint="12_joint" gear="146.93043852371898"/>
    <motor name="14_joint" joint="14_joint" gear="165.00373101146249"/>
    <motor name="21_joint" joint="21_joint" gear="162.08497707929914"/>
    <motor name="24_joint" joint="24_joint" gear="147.9360006054105"/>
    <motor name="111_joint" joint="111_joint" gear="155.73612231354701"/>
    <motor name="124_joint" joint="124_joint" gear="158.16943712923228"/>
    <motor name="224_joint" joint="224_joint" gear="184.02747240900172"/>
    <motor name="211_joint" joint="211_joint" gear="142.27139022795984"/>
  </actuator>
</mujoco>