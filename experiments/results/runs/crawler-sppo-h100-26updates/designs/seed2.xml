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
        <geom name="1_geom" type="capsule" fromto="-0.00021699062189005266 -0.00020651486098124464 -0 0.40080000947825367 0.38145039411252779 0" size="0.086095287677027316"/>
        <body name="11" pos="0.40080000947825367 0.38145039411252779 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-2.6202695122878055e-05 -2.4357135245800362e-05 -0 0.3767295697692612 0.35019501005262232 0" size="0.080388683989740375"/>
          <body name="111" pos="0.3767295697692612 0.35019501005262232 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.00069384133995230995 -0.00065388614256062369 -0 0.37432767868629635 0.35277183381243704 0" size="0.080248747941150972"/>
          </body>
          <body name="211" pos="0.3767295697692612 0.35019501005262232 0">
            <joint name="211_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="211_geom" type="capsule" fromto="-6.1066799223452069e-05 -4.8649369463612795e-05 -0 0.40689868535764395 0.324159195011815 0" size="0.073558988480496662"/>
          </body>
        </body>
        <body name="21" pos="0.40080000947825367 0.38145039411252779 0">
          <joint name="21_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="21_geom" type="capsule" fromto="-2.249422986232436e-05 -2.3831300286792813e-05 -0 0.36872819755551189 0.39064562129646818 0" size="0.0811919227815045"/>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="0.00070456054547017274 -0.00065515237076243919 -0 -0.43772998910687982 0.40703363530782566 0" size="0.076661760049846789"/>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="0.00013278726990104245 0.00012322007869323883 -0 -0.42415808610827388 -0.39359791633327934 0" size="0.077458159111933086"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-0.00048961143425455889 0.00052186384126012299 -0 0.40504621136157037 -0.43172801319649856 0" size="0.082728208741495349"/>
        <body name="14" pos="0.40504621136157037 -0.43172801319649856 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-0.00014000551006375031 0.00015037858448728515 -0 0.41103515587740003 -0.44148894487944773 0" size="0.079539010180148084"/>
        </body>
        <body name="24" pos="0.40504621136157037 -0.43172801319649856 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-0.00037234926664834306 0.0003979475318631186 -0 0.39771497985769755 -0.42505708697644606 0" size="0.079854329490641709"/>
          <body name="124" pos="0.39771497985769755 -0.42505708697644606 0">
            <joint name="124_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="124_geom" type="capsule" fromto="-2.3959898817729624e-05 2.4747174424552373e-05 -0 0.43319187017185357 -0.44742571126837216 0" size="0.079567431050219781"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="130.94813723639328"/>
    <motor name="2_joint" joint="2_joint" gear="183.74928325298856"/>
    <motor name="3_joint" joint="3_joint" gear="164.24911297200302"/>
    <motor name="4_joint" joint="4_joint" gear="149.44306625000937"/>
    <motor name="11_joint" joint="11_joint" gear="171.97825309893233"/>
    <motor name="14_joint" joint="14_joint" gear="147.02550847011429"/>
    <motor name="21_joint" joint="21_joint" gear="166.98572784160567"/>
    <motor name="24_joint" joint="24_joint" gear="137.35055888861385"/>
    <motor name="111_joint" joint="111_joint" gear="146.52392775183475"/>
    <motor name="211_joint" joint="211_joint" gear="130.48725861082522"/>
    <motor name="124_joint" joint="124_joint" gear="160.52992363716285"/>
  </actuator>
</mujoco>