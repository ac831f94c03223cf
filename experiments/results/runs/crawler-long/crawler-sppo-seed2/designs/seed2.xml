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
        <geom name="1_geom" type="capsule" fromto="-0.00011132068054189326 -0.00011482922188470421 -0 0.4218223735046237 0.43511712906629718 0" size="0.087897332313223817"/>
        <body name="11" pos="0.4218223735046237 0.43511712906629718 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-0.00077279059589050196 -0.00063265638101875257 -0 0.41490018531025119 0.33966413556045116 0" size="0.079493454226317262"/>
          <body name="111" pos="0.41490018531025119 0.33966413556045116 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.00073220114151280867 -0.00069758452402508299 -0 0.37400156434066267 0.35631971660980222 0" size="0.078320425748118261"/>
          </body>
          <body name="211" pos="0.41490018531025119 0.33966413556045116 0">
            <joint name="211_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="211_geom" type="capsule" fromto="-0.00012764664430893222 -0.00011647371566181978 -0 0.3961684140027586 0.36149173726083206 0" size="0.077192384634752836"/>
          </body>
        </body>
        <body name="21" pos="0.4218223735046237 0.43511712906629718 0">
          <joint name="21_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="21_geom" type="capsule" fromto="-0.00016216543469625361 -0.0002017129680498932 -0 0.34017333563722252 0.42313192889311746 0" size="0.080713615607113334"/>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="0.0015174118808110538 -0.0014184172891977618 -0 -0.45118554078250028 0.4217506003313205 0" size="0.077972456918505822"/>
        <body name="12" pos="-0.45118554078250028 0.4217506003313205 0">
          <joint name="12_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="12_geom" type="capsule" fromto="0.0017582137383113034 -0.0015898256356659155 -0 -0.36709011711638706 0.33193306710921833 0" size="0.080091087494648883"/>
        </body>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="5.7335099173183526e-05 5.2996240615780615e-05 -0 -0.42846097113126669 -0.39603700085974486 0" size="0.076091148022006755"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-0.00053863100419699141 0.00061380241249370097 -0 0.39926125862927764 -0.45498220832511627 0" size="0.081973498774745773"/>
        <body name="14" pos="0.39926125862927764 -0.45498220832511627 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-6.2615844900908672e-05 6.6555104672102287e-05 -0 0.41154342051814408 -0.43743425442946637 0" size="0.082006349743285967"/>
        </body>
        <body name="24" pos="0.39926125862927764 -0.45498220832511627 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-9.1790554182709868e-07 9.9405918491331931e-07 -0 0.40153746911652888 -0.43485085455265726 0" size="0.078750641163450735"/>
          <body name="124" pos="0.40153746911652888 -0.43485085455265726 0">
            <joint name="124_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="124_geom" type="capsule" fromto="-0.0001847804901703689 0.00017811952766450754 -0 0.43463200831511184 -0.41896440450821149 0" size="0.078842085674368456"/>
          </body>
          <body name="224" pos="0.40153746911652888 -0.43485085455265726 0">
            <joint name="224_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="224_geom" type="capsule" fromto="-3.7890666017491779e-05 3.1817861659173283e-05 -0 0.44703165283601254 -0.37538509564972211 0" size="0.075695126624179015"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="132.77934705679203"/>
    <motor name="2_joint" joint="2_joint" gear="175.95331538535339"/>
    <motor name="3_joint" joint="3_joint" gear="150.30109033811135"/>
    <motor name="4_joint" joint="4_joint" gear="159.8547257281505"/>
    <motor name="11_joint" joint="11_joint" gear="153.17434073121765"/>
    <motor name="12_joint" joint="12_joint" gear="146.18058991927649"/>
    <motor name="14_joint" joint="14_joint" gear="168.51315484973074"/>
    <motor name="21_joint" joint="21_joint" gear="172.25364632916208"/>
    <motor name="24_joint" joint="24_joint" gear="151.90794555465811"/>
    <motor name="111_joint" joint="111_joint" gear="151.10536666853767"/>
    <motor name="124_joint" joint="124_joint" gear="165.71170520202705"/>
    <motor name="224_joint" joint="224_joint" gear="177.91300497690065"/>
    <motor name="211_joint" joint="211_joint" gear="144.90800489238205"/>
  </actuator>
</mujoco>