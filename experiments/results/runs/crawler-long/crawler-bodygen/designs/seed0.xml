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
        <geom name="1_geom" type="capsule" fromto="-0.0015861711995747972 -0.0017056253084124391 -0 0.42280169175454063 0.45464276875626963 0" size="0.083425576064690393"/>
        <body name="11" pos="0.42280169175454063 0.45464276875626963 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-0.0013472007119363894 -0.0012298382131041184 -0 0.41143630266614017 0.37559369052722325 0" size="0.079526321130211713"/>
          <body name="111" pos="0.41143630266614017 0.37559369052722325 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.00015070594922558241 -0.00016004556472128573 -0 0.39148225199372 0.41574336262539457 0" size="0.077084524573028751"/>
          </body>
          <body name="211" pos="0.41143630266614017 0.37559369052722325 0">
            <joint name="211_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="211_geom" type="capsule" fromto="-0.00024708457726457637 -0.00022474511873375231 -0 0.43666979298097974 0.39718951930320756 0" size="0.08078707945771274"/>
          </body>
        </body>
        <body name="21" pos="0.42280169175454063 0.45464276875626963 0">
          <joint name="21_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="21_geom" type="capsule" fromto="-2.206957134541059e-05 -2.3739150508803416e-05 -0 0.39940909913313205 0.42962468869513093 0" size="0.080278437515663881"/>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="0.00022627872481647385 -0.00026841256986674493 -0 -0.3906723555674429 0.46341683699517566 0" size="0.077830029325511474"/>
        <body name="12" pos="-0.3906723555674429 0.46341683699517566 0">
          <joint name="12_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="12_geom" type="capsule" fromto="0.00024695586511995499 -0.00026502918780134274 -0 -0.40661498284462971 0.43637286605371384 0" size="0.077790359908409851"/>
          <body name="112" pos="-0.40661498284462971 0.43637286605371384 0">
            <joint name="112_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="112_geom" type="capsule" fromto="1.19740073439545e-05 -1.1821843993906417e-05 -0 -0.35394057165752602 0.34944276390158424 0" size="0.075802249794531734"/>
          </body>
        </body>
        <body name="22" pos="-0.3906723555674429 0.46341683699517566 0">
          <joint name="22_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="22_geom" type="capsule" fromto="0.00086537218963170215 -0.00070928123407554061 -0 -0.43608408638307727 0.35742569804806512 0" size="0.083740199256042619"/>
        </body>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="0.00047390515181105325 0.00046164026931858851 -0 -0.4542416021529504 -0.44248562133631619 0" size="0.078805458318196742"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-0.0013130910373205797 0.0013483429496019869 -0 0.41495221847653962 -0.42609223755439352 0" size="0.0741283256000006"/>
        <body name="14" pos="0.41495221847653962 -0.42609223755439352 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-0.0044829507109578302 0.0042396712246008097 -0 0.41762004426767774 -0.39495675921002671 0" size="0.081856413029307878"/>
          <body name="114" pos="0.41762004426767774 -0.39495675921002671 0">
            <joint name="114_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="114_geom" type="capsule" fromto="-2.8235187802582859e-06 3.2240851509291264e-06 -0 0.38925616479967307 -0.44447907682181037 0" size="0.077644511791023371"/>
          </body>
          <body name="214" pos="0.41762004426767774 -0.39495675921002671 0">
            <joint name="214_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="214_geom" type="capsule" fromto="-5.4434221608892281e-06 5.3797272914878964e-06 -0 0.4481859811010851 -0.44294164276207998 0" size="0.076162826377913689"/>
          </body>
        </body>
        <body name="24" pos="0.41495221847653962 -0.42609223755439352 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-0.00013898915445992785 0.00020222966350144005 -0 0.29848755037364216 -0.43430033879970209 0" size="0.079007578485665947"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="166.8471958086898"/>
    <motor name="2_joint" joint="2_joint" gear="172.44150046744286"/>
    <motor name="3_joint" joint="3_joint" gear="202.14868474018687"/>
    <motor name="4_joint" joint="4_joint" gear="185.34521702081685"/>
    <motor name="11_joint" joint="11_joint" gear="126.35442974925949"/>
    <motor name="12_joint" joint="12_joint" gear="126.64974197107418"/>
    <motor name="14_joint" joint="14_joint" gear="150.61129991912688"/>
    <motor name="21_joint" joint="21_joint" gear="144.90203018104233"/>
    <motor name="22_joint" joint="22_joint" gear="111.61887002329703"/>
    <motor name="24_joint" joint="24_joint" gear="154.60968595341978"/>
    <motor name="111_joint" joint="111_joint" gear="179.11689406328065"/>
    <motor name="114_joint" joint="114_joint" gear="131.92322263620451"/>
    <motor name="211_joint" joint="211_joint" gear="128.91787414963548"/>
    <motor name="112_joint" joint="112_joint" gear="168.89939671920942"/>
    <motor name="214_joint" joint="214_joint" gear="173.31713896804817"/>
  </actuator>
</mujoco>