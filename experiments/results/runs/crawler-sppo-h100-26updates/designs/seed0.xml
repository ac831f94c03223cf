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
        <geom name="1_geom" type="capsule" fromto="-4.0870940530235908e-05 -4.7065740609861637e-05 -0 0.37496188223854432 0.43179477788060949 0" size="0.082508617080055899"/>
        <body name="11" pos="0.37496188223854432 0.43179477788060949 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-0.0011658358490989824 -0.0010633615974947907 -0 0.37860708345947869 0.34532840399569276 0" size="0.081127946910116891"/>
          <body name="111" pos="0.37860708345947869 0.34532840399569276 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.00032519870060653927 -0.00039184052921453869 -0 0.35971160322400952 0.43342603986121764 0" size="0.078627678661893255"/>
          </body>
          <body name="211" pos="0.37860708345947869 0.34532840399569276 0">
            <joint name="211_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="211_geom" type="capsule" fromto="-3.2990529238286321e-05 -3.5307350490892188e-05 -0 0.38972826515229841 0.4170976571655125 0" size="0.081547326400114944"/>
          </body>
        </body>
        <body name="21" pos="0.37496188223854432 0.43179477788060949 0">
          <joint name="21_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="21_geom" type="capsule" fromto="-0.00015204075409633666 -0.0001771640231801478 -0 0.3774891542697324 0.43986559837056638 0" size="0.084656232904095852"/>
          <body name="121" pos="0.3774891542697324 0.43986559837056638 0">
            <joint name="121_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="121_geom" type="capsule" fromto="-0.00042198379201219261 -0.00039484419593412487 -0 0.41052656651745489 0.38412383398246264 0" size="0.084602229348611668"/>
          </body>
          <body name="221" pos="0.3774891542697324 0.43986559837056638 0">
            <joint name="221_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="221_geom" type="capsule" fromto="-0.00021167860851734684 -0.00021271435240278211 -0 0.40494817624923818 0.40692958854406602 0" size="0.081992745031033404"/>
          </body>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="0.00022152494658314107 -0.00025462249127676409 -0 -0.3966891995089869 0.45595764178936271 0" size="0.07658771112688878"/>
        <body name="12" pos="-0.3966891995089869 0.45595764178936271 0">
          <joint name="12_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="12_geom" type="capsule" fromto="0.00020789737697408779 -0.0002594498201440959 -0 -0.37514524913713526 0.46817025223301934 0" size="0.076315097260623771"/>
          <body name="112" pos="-0.37514524913713526 0.46817025223301934 0">
            <joint name="112_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="112_geom" type="capsule" fromto="0.00034664919846614638 -0.00034541089679294333 -0 -0.38141195413159429 0.38004947280156198 0" size="0.074754016938834295"/>
          </body>
          <body name="212" pos="-0.37514524913713526 0.46817025223301934 0">
            <joint name="212_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="212_geom" type="capsule" fromto="0.00014520754766160802 -0.00012435957547504996 -0 -0.43645369646308974 0.37379046255332293 0" size="0.077273713537312411"/>
          </body>
        </body>
        <body name="22" pos="-0.3966891995089869 0.45595764178936271 0">
          <joint name="22_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="22_geom" type="capsule" fromto="0.00016163987043054976 -0.00015548997670764491 -0 -0.44390901111927294 0.42701965558000154 0" size="0.082866570998235023"/>
        </body>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="1.1820858877193958e-05 1.0150245247584086e-05 -0 -0.40903809192446727 -0.35122971958047366 0" size="0.077441545968503528"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-3.0802892548544257e-05 3.1110448116971676e-05 -0 0.37625209021313588 -0.38000882913936296 0" size="0.077471193639153363"/>
        <body name="14" pos="0.37625209021313588 -0.38000882913936296 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-0.00074054178505521089 0.00075229818098036859 -0 0.38883957551862958 -0.39501255872284735 0" size="0.083166520342691147"/>
          <body name="114" pos="0.38883957551862958 -0.39501255872284735 0">
            <joint name="114_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="114_geom" type="capsule" fromto="-2.4277836161977984e-06 2.8334536950043088e-06 -0 0.37361604667536019 -0.43604535466102784 0" size="0.077431095454872034"/>
          </body>
          <body name="214" pos="0.38883957551862958 -0.39501255872284735 0">
            <joint name="214_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="214_geom" type="capsule" fromto="-0.00022654043766441736 0.00024352048998507229 -0 0.39114867880183568 -0.42046673389030004 0" size="0.078254584668411231"/>
          </body>
        </body>
        <body name="24" pos="0.37625209021313588 -0.38000882913936296 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-0.00046168388039875244 0.00060757960706439075 -0 0.2934826953028794 -0.38622552846833946 0" size="0.080927607492705278"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="160.55477707527842"/>
    <motor name="2_joint" joint="2_joint" gear="149.08304158491435"/>
    <motor name="3_joint" joint="3_joint" gear="204.41405428225914"/>
    <motor name="4_joint" joint="4_joint" gear="185.24757039915076"/>
    <motor name="11_joint" joint="11_joint" gear="125.84152593073409"/>
    <motor name="12_joint" joint="12_joint" gear="134.48626001587041"/>
    <motor name="14_joint" joint="14_joint" gear="124.03349390248181"/>
    <motor name="21_joint" joint="21_joint" gear="135.09741830391414"/>
    <motor name="22_joint" joint="22_joint" gear="110.90813076354769"/>
    <motor name="24_joint" joint="24_joint" gear="142.2476775537518"/>
    <motor name="111_joint" joint="111_joint" gear="163.53852383437064"/>
    <motor name="112_joint" joint="112_joint" gear="166.55180840454247"/>
    <motor name="114_joint" joint="114_joint" gear="135.62039578498218"/>
    <motor name="211_joint" joint="211_joint" gear="135.71248363569038"/>
    <motor name="212_joint" joint="212_joint" gear="180.41919523115214"/>
    <motor name="214_joint" joint="214_joint" gear="175.49929869327124"/>
    <motor name="121_joint" joint="121_joint" gear="163.80297750305616"/>
    <motor name="221_joint" joint="221_joint" gear="168.88373971532184"/>
  </actuator>
</mujoco>