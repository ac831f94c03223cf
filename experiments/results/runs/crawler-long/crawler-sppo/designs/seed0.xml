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
        <geom name="1_geom" type="capsule" fromto="-0.00013957179480195725 -0.00016007515536911598 -0 0.37489204062347969 0.42996439025950617 0" size="0.083565462502877844"/>
        <body name="11" pos="0.37489204062347969 0.42996439025950617 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-0.00064805871340274418 -0.00058119312300923347 -0 0.38140459846548369 0.34205192388868899 0" size="0.080388517698693221"/>
          <body name="111" pos="0.38140459846548369 0.34205192388868899 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.00060222211484983713 -0.00071468498244283806 -0 0.36009142614502387 0.42733723692037295 0" size="0.079203721760133197"/>
          </body>
          <body name="211" pos="0.38140459846548369 0.34205192388868899 0">
            <joint name="211_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="211_geom" type="capsule" fromto="-1.59888807253342e-06 -1.637763705700025e-06 -0 0.40016978627338862 0.40989958167480989 0" size="0.081609453493797141"/>
          </body>
        </body>
        <body name="21" pos="0.37489204062347969 0.42996439025950617 0">
          <joint name="21_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="21_geom" type="capsule" fromto="-3.668422390162798e-06 -4.3837601236094891e-06 -0 0.37064389771494644 0.44291898970496424 0" size="0.083820841543536778"/>
          <body name="121" pos="0.37064389771494644 0.44291898970496424 0">
            <joint name="121_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="121_geom" type="capsule" fromto="-8.7443102775510185e-05 -9.0201464613478617e-05 -0 0.40009129773609553 0.41271203662057609 0" size="0.083460422865039088"/>
          </body>
          <body name="221" pos="0.37064389771494644 0.44291898970496424 0">
            <joint name="221_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="221_geom" type="capsule" fromto="-0.00016485939138772426 -0.00016382604076941765 -0 0.42101515215694318 0.41837619865762665 0" size="0.081113793464381134"/>
          </body>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="0.00034790590779283968 -0.00038610196780065252 -0 -0.41107142983430384 0.45620233635169993 0" size="0.076167676742503965"/>
        <body name="12" pos="-0.41107142983430384 0.45620233635169993 0">
          <joint name="12_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="12_geom" type="capsule" fromto="0.00013930047572895032 -0.00017183461566209929 -0 -0.37322089803530956 0.46038801544187835 0" size="0.076889779274017273"/>
          <body name="112" pos="-0.37322089803530956 0.46038801544187835 0">
            <joint name="112_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="112_geom" type="capsule" fromto="0.00036525154678637435 -0.00037801692516904322 -0 -0.37304913854175759 0.3860870392726734 0" size="0.076807953256138206"/>
          </body>
          <body name="212" pos="-0.37322089803530956 0.46038801544187835 0">
            <joint name="212_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="212_geom" type="capsule" fromto="0.0003704368217132636 -0.00031325987073991185 -0 -0.42743743407302337 0.36146243434395764 0" size="0.079055233447193091"/>
          </body>
        </body>
        <body name="22" pos="-0.41107142983430384 0.45620233635169993 0">
          <joint name="22_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="22_geom" type="capsule" fromto="0.0006057471365268892 -0.00057993441062480157 -0 -0.44568429629036549 0.42669233432258935 0" size="0.083047364349024697"/>
          <body name="122" pos="-0.44568429629036549 0.42669233432258935 0">
            <joint name="122_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="122_geom" type="capsule" fromto="0.0017271203901983874 -0.0017324508110112165 -0 -0.38318037722499293 0.38436298885381703 0" size="0.076203548197431248"/>
          </body>
          <body name="222" pos="-0.44568429629036549 0.42669233432258935 0">
            <joint name="222_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="222_geom" type="capsule" fromto="0.00014021171619430178 -0.00015634235022863796 -0 -0.39145030415998627 0.43648464059364123 0" size="0.079837856730057569"/>
          </body>
        </body>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="4.5448225556750868e-06 3.9297970424296957e-06 -0 -0.41210119673093387 -0.3563338379564977 0" size="0.078709737647098932"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-6.9681988223143656e-05 7.3623131330847682e-05 -0 0.37110455010693322 -0.39209384988420015 0" size="0.076212328148797859"/>
        <body name="14" pos="0.37110455010693322 -0.39209384988420015 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-0.00052156237705078918 0.00052351090527853977 -0 0.38320037529583817 -0.38463199072862819 0" size="0.083760736041624539"/>
          <body name="114" pos="0.38320037529583817 -0.38463199072862819 0">
            <joint name="114_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="114_geom" type="capsule" fromto="-9.0374418290806167e-07 1.085814179479197e-06 -0 0.37106802991063959 -0.4458240905428561 0" size="0.078083185215874734"/>
          </body>
          <body name="214" pos="0.38320037529583817 -0.38463199072862819 0">
            <joint name="214_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="214_geom" type="capsule" fromto="-0.00050564388559583696 0.00056314725948361803 -0 0.40176996365149797 -0.44746047647063003 0" size="0.077105422635264112"/>
          </body>
        </body>
        <body name="24" pos="0.37110455010693322 -0.39209384988420015 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-9.4434281075042836e-05 0.00012093131158079488 -0 0.30182587205416267 -0.3865142844421291 0" size="0.08142787685337835"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="164.81789639344237"/>
    <motor name="2_joint" joint="2_joint" gear="155.35160325074617"/>
    <motor name="3_joint" joint="3_joint" gear="208.9971406076105"/>
    <motor name="4_joint" joint="4_joint" gear="197.02477902931759"/>
    <motor name="11_joint" joint="11_joint" gear="124.24234620829587"/>
    <motor name="12_joint" joint="12_joint" gear="135.4771563046298"/>
    <motor name="14_joint" joint="14_joint" gear="127.64298567511406"/>
    <motor name="21_joint" joint="21_joint" gear="141.23369658523455"/>
    <motor name="22_joint" joint="22_joint" gear="105.52337153891879"/>
    <motor name="24_joint" joint="24_joint" gear="149.89483286919662"/>
    <motor name="111_joint" joint="111_joint" gear="164.78258370129427"/>
    <motor name="112_joint" joint="112_joint" gear="171.03075991577563"/>
    <motor name="211_joint" joint="211_joint" gear="140.03665033029404"/>
    <motor name="212_joint" joint="212_joint" gear="183.84540870127299"/>
    <motor name="114_joint" joint="114_joint" gear="142.27585284988086"/>
    <motor name="121_joint" joint="121_joint" gear="171.81652397861143"/>
    <motor name="122_joint" joint="122_joint" gear="159.97898516064589"/>
    <motor name="214_joint" joint="214_joint" gear="185.39835011481807"/>
    <motor name="221_joint" joint="221_joint" gear="182.74006968013256"/>
    <motor name="222_joint" joint="222_joint" gear="171.35694326866829"/>
  </actuator>
</mujoco>