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
        <geom name="1_geom" type="capsule" fromto="-4.4743742866904298e-05 -5.0167559147786506e-05 -0 0.37403629834446539 0.41937680932130195 0" size="0.081927127796292493"/>
        <body name="11" pos="0.37403629834446539 0.41937680932130195 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-1.7745164202808437e-06 -1.7826535103970156e-06 -0 0.41232703839822848 0.41421777450550534 0" size="0.080418293111619937"/>
          <body name="111" pos="0.41232703839822848 0.41421777450550534 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.0018240148984754376 -0.0018312823209712815 -0 0.40013834923576552 0.40173262044655245 0" size="0.078021482695406152"/>
          </body>
          <body name="211" pos="0.41232703839822848 0.41421777450550534 0">
            <joint name="211_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="211_geom" type="capsule" fromto="-9.0090900501305311e-06 -9.9265984217373524e-06 -0 0.40067864901386674 0.44148476958194871 0" size="0.082009875334400198"/>
          </body>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="4.1145369832407447e-06 -4.580619754126673e-06 -0 -0.33624778764275226 0.37433695811494472 0" size="0.083141813936518191"/>
        <body name="12" pos="-0.33624778764275226 0.37433695811494472 0">
          <joint name="12_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="12_geom" type="capsule" fromto="0.00046695745838736902 -0.00045302827689388712 -0 -0.43846174917902259 0.42538258495846171 0" size="0.078902993593494675"/>
        </body>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="3.7105769114321646e-05 3.5340105020034272e-05 -0 -0.42529807769660727 -0.40506042832071804 0" size="0.080886723414178852"/>
        <body name="13" pos="-0.42529807769660727 -0.40506042832071804 0">
          <joint name="13_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="13_geom" type="capsule" fromto="0.00012703629728867764 0.00013107441217785672 -0 -0.39667589119408675 -0.40928506555288624 0" size="0.077195851724763648"/>
          <body name="113" pos="-0.39667589119408675 -0.40928506555288624 0">
            <joint name="113_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="113_geom" type="capsule" fromto="0.00043371985957962043 0.00034220552477572005 -0 -0.39415161203951171 -0.31098612678217996 0" size="0.077074250563459887"/>
          </body>
        </body>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-0.00063061554645522683 0.00076340505085081682 -0 0.37200995957535499 -0.45034456207590107 0" size="0.081449575825918219"/>
        <body name="14" pos="0.37200995957535499 -0.45034456207590107 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-0.0010749359310214522 0.0011328993072780315 -0 0.40257780869815352 -0.42428586433635945 0" size="0.084309284042937777"/>
          <body name="114" pos="0.40257780869815352 -0.42428586433635945 0">
            <joint name="114_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="114_geom" type="capsule" fromto="-0.00016847063477439233 0.00016830880099556831 -0 0.41803357915687067 -0.41763201389963234 0" size="0.075431992995832892"/>
          </body>
        </body>
        <body name="24" pos="0.37200995957535499 -0.45034456207590107 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-0.00092152792106026853 0.0011186118728702056 -0 0.35930149794642763 -0.43614405202231304 0" size="0.083194158002674296"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="133.75664042627676"/>
    <motor name="2_joint" joint="2_joint" gear="97.988966520348015"/>
    <motor name="3_joint" joint="3_joint" gear="142.33726603080697"/>
    <motor name="4_joint" joint="4_joint" gear="129.28475859868735"/>
    <motor name="11_joint" joint="11_joint" gear="158.60975639504161"/>
    <motor name="12_joint" joint="12_joint" gear="121.37556445790588"/>
    <motor name="13_joint" joint="13_joint" gear="97.407117481852495"/>
    <motor name="14_joint" joint="14_joint" gear="157.85912531859256"/>
    <motor name="24_joint" joint="24_joint" gear="138.44240041238595"/>
    <motor name="111_joint" joint="111_joint" gear="120.58787985795631"/>
    <motor name="211_joint" joint="211_joint" gear="98.718159687577284"/>
    <motor name="113_joint" joint="113_joint" gear="107.16552772108483"/>
    <motor name="114_joint" joint="114_joint" gear="97.109220909691004"/>
  </actuator>
</mujoco>