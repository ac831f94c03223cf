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
        <geom name="1_geom" type="capsule" fromto="-0.00024867343215253997 -0.00027991247228423353 -0 0.37925899173325761 0.42690254882943068 0" size="0.082888474785212954"/>
        <body name="11" pos="0.37925899173325761 0.42690254882943068 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-0.00089504046672870456 -0.00081682463181424866 -0 0.37849658731987068 0.34542051122054351 0" size="0.081135592333880679"/>
          <body name="111" pos="0.37849658731987068 0.34542051122054351 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.00018420915099001738 -0.00023107426864016228 -0 0.34326794775624547 0.43059961760359222 0" size="0.077815055939911587"/>
          </body>
          <body name="211" pos="0.37849658731987068 0.34542051122054351 0">
            <joint name="211_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="211_geom" type="capsule" fromto="-2.4453119616907065e-05 -2.4378481617428324e-05 -0 0.40541367943202777 0.40417623952791015 0" size="0.080400164388467782"/>
          </body>
        </body>
        <body name="21" pos="0.37925899173325761 0.42690254882943068 0">
          <joint name="21_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="21_geom" type="capsule" fromto="-1.0706141203398008e-05 -1.3280942892285594e-05 -0 0.35898563163018082 0.44532082869580503 0" size="0.083192819880096011"/>
          <body name="121" pos="0.35898563163018082 0.44532082869580503 0">
            <joint name="121_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="121_geom" type="capsule" fromto="-0.00038514142352307455 -0.0004028566015884905 -0 0.38600757633560479 0.4037625944451414 0" size="0.085409490143268346"/>
          </body>
          <body name="221" pos="0.35898563163018082 0.44532082869580503 0">
            <joint name="221_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="221_geom" type="capsule" fromto="-0.0002782268018898171 -0.00028205370730453004 -0 0.40938144283560751 0.41501233119585612 0" size="0.081579096774954424"/>
          </body>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="0.00029438372353812894 -0.0003262066044385436 -0 -0.41505303081578154 0.4599202639911103 0" size="0.077533403156076999"/>
        <body name="12" pos="-0.41505303081578154 0.4599202639911103 0">
          <joint name="12_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="12_geom" type="capsule" fromto="0.00024419150275733034 -0.0002919671608791941 -0 -0.38886320651970507 0.46494364093727591 0" size="0.077673532064572171"/>
          <body name="112" pos="-0.38886320651970507 0.46494364093727591 0">
            <joint name="112_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="112_geom" type="capsule" fromto="0.00033547466396414212 -0.00034651555954997334 -0 -0.37376098579308276 0.38606193266470656 0" size="0.075839105862800876"/>
          </body>
          <body name="212" pos="-0.38886320651970507 0.46494364093727591 0">
            <joint name="212_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="212_geom" type="capsule" fromto="0.0005762720382721274 -0.00049227821311049623 -0 -0.43455892970140897 0.37122032511943626 0" size="0.079464786904545698"/>
          </body>
        </body>
        <body name="22" pos="-0.41505303081578154 0.4599202639911103 0">
          <joint name="22_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="22_geom" type="capsule" fromto="0.00031534607887175194 -0.00030110731688048241 -0 -0.44811338559346742 0.42787980645591839 0" size="0.084121087750240228"/>
        </body>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="3.8970922765974401e-06 3.3848085515776667e-06 -0 -0.40602625598229269 -0.35265296427978088 0" size="0.078806549886813571"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-8.5847284244247178e-05 9.1173731408998148e-05 -0 0.36250931536008868 -0.3850014271606429 0" size="0.078037057764643869"/>
        <body name="14" pos="0.36250931536008868 -0.3850014271606429 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-0.00059071319563539361 0.00060434396323422548 -0 0.37692329235103594 -0.38562083599587893 0" size="0.083343968141523131"/>
        </body>
        <body name="24" pos="0.36250931536008868 -0.3850014271606429 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-0.00013880099435922732 0.00018293666459955323 -0 0.28531795021388828 -0.37604279712453109 0" size="0.081305057126181135"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="157.4320682752261"/>
    <motor name="2_joint" joint="2_joint" gear="150.22552528669206"/>
    <motor name="3_joint" joint="3_joint" gear="205.97072324714571"/>
    <motor name="4_joint" joint="4_joint" gear="193.77770062562132"/>
    <motor name="11_joint" joint="11_joint" gear="123.78051822272319"/>
    <motor name="12_joint" joint="12_joint" gear="130.01736956840071"/>
    <motor name="14_joint" joint="14_joint" gear="119.55092791107847"/>
    <motor name="21_joint" joint="21_joint" gear="131.95227777195353"/>
    <motor name="22_joint" joint="22_joint" gear="102.15851270244383"/>
    <motor name="24_joint" joint="24_joint" gear="145.64073696817331"/>
    <motor name="111_joint" joint="111_joint" gear="160.28773611640858"/>
    <motor name="211_joint" joint="211_joint" gear="137.32739112980414"/>
    <motor name="112_joint" joint="112_joint" gear="173.0952106316301"/>
    <motor name="121_joint" joint="121_joint" gear="158.33569494329714"/>
    <motor name="212_joint" joint="212_joint" gear="182.13664871520578"/>
    <motor name="221_joint" joint="221_joint" gear="169.86726429808266"/>
  </actuator>
</mujoco>