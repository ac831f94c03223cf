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
        <geom name="1_geom" type="capsule" fromto="-0.0001628210668762692 -0.00018813508649492469 -0 0.3837872043339341 0.44345513924115898 0" size="0.083001261704742951"/>
        <body name="11" pos="0.3837872043339341 0.44345513924115898 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-0.0002241510794228016 -0.0002209592835148444 -0 0.3873104875595379 0.38179538572516458 0" size="0.080613920230222097"/>
          <body name="111" pos="0.3873104875595379 0.38179538572516458 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.0019586818346129216 -0.0024007909423970908 -0 0.35853385738377885 0.43946128571707133 0" size="0.079305135997728177"/>
          </body>
          <body name="211" pos="0.3873104875595379 0.38179538572516458 0">
            <joint name="211_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="211_geom" type="capsule" fromto="-5.4500561417177141e-07 -5.6752600605891576e-07 -0 0.40363507175410451 0.42031383571346648 0" size="0.081891751513941208"/>
          </body>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="0.00014622992344725524 -0.00015964071967963491 -0 -0.41334281330057077 0.45125062390878701 0" size="0.079175906647454442"/>
        <body name="12" pos="-0.41334281330057077 0.45125062390878701 0">
          <joint name="12_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="12_geom" type="capsule" fromto="0.0012500443867051575 -0.0015918999207048174 -0 -0.37210962825198995 0.47387220326565849 0" size="0.078556329639157929"/>
          <body name="112" pos="-0.37210962825198995 0.47387220326565849 0">
            <joint name="112_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="112_geom" type="capsule" fromto="2.8455375354983021e-05 -2.9735539244815409e-05 -0 -0.40083913309966401 0.41887227367238355 0" size="0.077218960640012185"/>
          </body>
          <body name="212" pos="-0.37210962825198995 0.47387220326565849 0">
            <joint name="212_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="212_geom" type="capsule" fromto="0.00020788971660178144 -0.00018185048687069174 -0 -0.44811164121577762 0.39198341052919405 0" size="0.077261498706955867"/>
          </body>
        </body>
        <body name="22" pos="-0.41334281330057077 0.45125062390878701 0">
          <joint name="22_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="22_geom" type="capsule" fromto="2.4711303478148967e-05 -2.517981517672965e-05 -0 -0.43737038768994807 0.44566267156023054 0" size="0.083963922576411151"/>
          <body name="122" pos="-0.43737038768994807 0.44566267156023054 0">
            <joint name="122_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="122_geom" type="capsule" fromto="0.00062025460213669217 -0.00061119434153114355 -0 -0.40452116527636162 0.39861219311357821 0" size="0.076615252551494983"/>
          </body>
          <body name="222" pos="-0.43737038768994807 0.44566267156023054 0">
            <joint name="222_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="222_geom" type="capsule" fromto="2.761416154652866e-05 -2.9937049832386815e-05 -0 -0.40854890607392291 0.44291581837434646 0" size="0.078899065943408064"/>
          </body>
        </body>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="6.6028948713581936e-05 5.1530340802579845e-05 -0 -0.43454235036575178 -0.3391257296043434 0" size="0.076035900302379472"/>
        <body name="13" pos="-0.43454235036575178 -0.3391257296043434 0">
          <joint name="13_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="13_geom" type="capsule" fromto="4.302786495826201e-05 3.7238731826335675e-05 -0 -0.38875648171549232 -0.33645170129626012 0" size="0.08330211183639194"/>
          <body name="113" pos="-0.38875648171549232 -0.33645170129626012 0">
            <joint name="113_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="113_geom" type="capsule" fromto="0.00058060508047216104 0.00042424731354703181 -0 -0.42694558166304825 -0.31196853445378692 0" size="0.081052006844083174"/>
          </body>
        </body>
        <body name="23" pos="-0.43454235036575178 -0.3391257296043434 0">
          <joint name="23_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="23_geom" type="capsule" fromto="0.001147638608156309 0.00094273081897176835 -0 -0.36628319614391774 -0.3008843158658544 0" size="0.085294049030333025"/>
        </body>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-0.00034737008980370348 0.00034152205320299174 -0 0.38747439344232681 -0.3809511938313016 0" size="0.076482078313191787"/>
        <body name="14" pos="0.38747439344232681 -0.3809511938313016 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-0.00071236153105537232 0.00063445658963304794 -0 0.40696073190384974 -0.3624548867704307 0" size="0.085747418911904225"/>
          <body name="114" pos="0.40696073190384974 -0.3624548867704307 0">
            <joint name="114_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="114_geom" type="capsule" fromto="-8.6655465831010528e-05 9.7175532730229725e-05 -0 0.37019022404804069 -0.41513171602521115 0" size="0.076538319212126171"/>
          </body>
          <body name="214" pos="0.40696073190384974 -0.3624548867704307 0">
            <joint name="214_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="214_geom" type="capsule" fromto="-0.00024116203004453807 0.00025348877843890677 -0 0.41607330461621084 -0.43734046238010249 0" size="0.076154345624942818"/>
          </body>
        </body>
        <body name="24" pos="0.38747439344232681 -0.3809511938313016 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-3.1316071217676602e-05 3.4933155080236297e-05 -0 0.31438289598575386 -0.35069489987125341 0" size="0.081716108231567178"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="164.47328089518277"/>
    <motor name="2_joint" joint="2_joint" gear="144.70342721541959"/>
    <motor name="3_joint" joint="3_joint" gear="223.32600115377284"/>
    <motor name="4_joint" joint="4_joint" gear="190.49077078796498"/>
    <motor name="11_joint" joint="11_joint" gear="122.64637612326283"/>
    <motor name="12_joint" joint="12_joint" gear="139.22588601425525"/>
    <motor name="14_joint" joint="14_joint" gear="118.62576439365937"/>
    <motor name="22_joint" joint="22_joint" gear="92.620026082995878"/>
    <motor name="24_joint" joint="24_joint" gear="157.83568179535101"/>
    <motor name="111_joint" joint="111_joint" gear="161.5543196938724"/>
    <motor name="112_joint" joint="112_joint" gear="178.70914571812963"/>
    <motor name="114_joint" joint="114_joint" gear="158.15241708742957"/>
    <motor name="13_joint" joint="13_joint" gear="128.75193289259772"/>
    <motor name="211_joint" joint="211_joint" gear="142.96671418951374"/>
    <motor name="212_joint" joint="212_joint" gear="188.92238946077453"/>
    <motor name="122_joint" joint="122_joint" gear="157.61111744460644"/>
    <motor name="23_joint" joint="23_joint" gear="142.33145638516112"/>
    <motor name="214_joint" joint="214_joint" gear="187.10090176203212"/>
    <motor name="222_joint" joint="222_joint" gear="183.18794838922295"/>
    <motor name="113_joint" joint="113_joint" gear="187.2344656400378"/>
  </actuator>
</mujoco>