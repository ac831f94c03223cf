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
        <geom name="1_geom" type="capsule" fromto="-0.00019809147242500833 -0.00018467068742877344 -0 0.40501198245800496 0.37757224125700251 0" size="0.086903753535164094"/>
        <body name="11" pos="0.40501198245800496 0.37757224125700251 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-0.00019525246551028522 -0.00017552089268321278 -0 0.38385989777444718 0.34506827735349987 0" size="0.079780385889890462"/>
          <body name="111" pos="0.38385989777444718 0.34506827735349987 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.00046650245995770857 -0.000439298124075209 -0 0.37396819346894095 0.35216004192045192 0" size="0.079862064457678378"/>
          </body>
        </body>
        <body name="21" pos="0.40501198245800496 0.37757224125700251 0">
          <joint name="21_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="21_geom" type="capsule" fromto="-1.04388934130748e-06 -1.1535435898538949e-06 -0 0.3556866197227857 0.39304934339507214 0" size="0.082173302309362262"/>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="0.00066997305551396195 -0.00064185897659915748 -0 -0.43691359244521094 0.4185793876352395 0" size="0.076830054079343041"/>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="5.3347727353198719e-06 4.8710231085993969e-06 -0 -0.42241601291269465 -0.38569556050953008 0" size="0.078636111426578947"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-4.358160058423673e-05 4.5768608473907713e-05 -0 0.41581796148098571 -0.43668450034681033 0" size="0.083268163946667528"/>
        <body name="14" pos="0.41581796148098571 -0.43668450034681033 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-7.9124271427499505e-06 8.440736402168989e-06 -0 0.41146957716223198 -0.43894321877209241 0" size="0.078126525005073569"/>
        </body>
        <body name="24" pos="0.41581796148098571 -0.43668450034681033 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-0.00021478920599312428 0.00023323216314880641 -0 0.39523143957927154 -0.42916813799498438 0" size="0.078648301671025225"/>
          <body name="124" pos="0.39523143957927154 -0.42916813799498438 0">
            <joint name="124_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="124_geom" type="capsule" fromto="-2.9738199928990812e-05 2.9121019214808541e-05 -0 0.43525013362782605 -0.42621703851911796 0" size="0.081157615806440014"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="126.91749775942446"/>
    <motor name="2_joint" joint="2_joint" gear="175.43869478933439"/>
    <motor name="3_joint" joint="3_joint" gear="148.24710089976011"/>
    <motor name="4_joint" joint="4_joint" gear="148.5665085377737"/>
    <motor name="11_joint" joint="11_joint" gear="154.93022411030452"/>
    <motor name="14_joint" joint="14_joint" gear="157.48767967317551"/>
    <motor name="21_joint" joint="21_joint" gear="174.027749219653"/>
    <motor name="24_joint" joint="24_joint" gear="140.45993424649612"/>
    <motor name="111_joint" joint="111_joint" gear="145.3921186407139"/>
    <motor name="124_joint" joint="124_joint" gear="153.62331612981728"/>
  </actuator>
</mujoco>