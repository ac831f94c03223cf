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
        <geom name="1_geom" type="capsule" fromto="-0.0004378928896880666 -0.00049817218656296892 -0 0.38712523570617718 0.44041597771279517 0" size="0.083014785811420688"/>
        <body name="11" pos="0.38712523570617718 0.44041597771279517 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-0.00048346362806977263 -0.00043608338514917945 -0 0.38802412717558932 0.34999711472372952 0" size="0.080415204103167867"/>
          <body name="111" pos="0.38802412717558932 0.34999711472372952 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.00025433890680888374 -0.00032076809857635208 -0 0.34274131257421325 0.43225977699355855 0" size="0.077934897076980827"/>
          </body>
          <body name="211" pos="0.38802412717558932 0.34999711472372952 0">
            <joint name="211_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="211_geom" type="capsule" fromto="-0.00029057011274453873 -0.00028723015390714059 -0 0.41111755554688334 0.40639196384755549 0" size="0.080960712954985636"/>
          </body>
        </body>
        <body name="21" pos="0.38712523570617718 0.44041597771279517 0">
          <joint name="21_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="21_geom" type="capsule" fromto="-3.4541725082684019e-05 -3.9440972333800689e-05 -0 0.38553494209818107 0.44021753252360307 0" size="0.083674584021857956"/>
          <body name="121" pos="0.38553494209818107 0.44021753252360307 0">
            <joint name="121_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="121_geom" type="capsule" fromto="-0.00048589060629457677 -0.00048228442820534199 -0 0.40408593730055187 0.40108689629341265 0" size="0.084906835745248585"/>
          </body>
          <body name="221" pos="0.38553494209818107 0.44021753252360307 0">
            <joint name="221_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="221_geom" type="capsule" fromto="-3.3235131423273474e-06 -3.2935110419937251e-06 -0 0.41627153733471456 0.41251376058032452 0" size="0.082516066261003912"/>
          </body>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="4.0741375374012366e-05 -4.4222740398639016e-05 -0 -0.41980984366531932 0.4556827442071768 0" size="0.077355206091480333"/>
        <body name="12" pos="-0.41980984366531932 0.4556827442071768 0">
          <joint name="12_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="12_geom" type="capsule" fromto="0.00046653921511962868 -0.00055203384546324559 -0 -0.39257947124199599 0.46452076939357967 0" size="0.077103097368395185"/>
          <body name="112" pos="-0.39257947124199599 0.46452076939357967 0">
            <joint name="112_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="112_geom" type="capsule" fromto="1.5453701789125581e-05 -1.5499055304263304e-05 -0 -0.37752700221807073 0.37863496824741683 0" size="0.075430477472259491"/>
          </body>
          <body name="212" pos="-0.39257947124199599 0.46452076939357967 0">
            <joint name="212_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="212_geom" type="capsule" fromto="0.00035756003102549081 -0.00029336780077584374 -0 -0.43524501864398474 0.35710611600524222 0" size="0.079291588195783663"/>
          </body>
        </body>
        <body name="22" pos="-0.41980984366531932 0.4556827442071768 0">
          <joint name="22_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="22_geom" type="capsule" fromto="0.00030344994758972187 -0.00027974367387515066 -0 -0.45232136697463565 0.41698488325591865 0" size="0.082796451996722614"/>
        </body>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="6.4193998548218463e-05 5.5845359541809816e-05 -0 -0.407006336924708 -0.35407383455452468 0" size="0.079261618075734147"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-0.00033123080222739059 0.00033135216963998493 -0 0.39934169830041188 -0.39948802245969245 0" size="0.076335811052626268"/>
        <body name="14" pos="0.39934169830041188 -0.39948802245969245 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-0.00096860366020431077 0.00097691851402632781 -0 0.39362496596735497 -0.39700398897458228 0" size="0.083328238046349229"/>
          <body name="114" pos="0.39362496596735497 -0.39700398897458228 0">
            <joint name="114_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="114_geom" type="capsule" fromto="-3.9047975988849342e-07 4.6603948233149819e-07 -0 0.36815475791836005 -0.43939448448530583 0" size="0.078314264834522612"/>
          </body>
          <body name="214" pos="0.39362496596735497 -0.39700398897458228 0">
            <joint name="214_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="214_geom" type="capsule" fromto="-0.00031290598049433409 0.0003235748372900315 -0 0.41535506416949652 -0.42951702966466315 0" size="0.075797684908736132"/>
          </body>
        </body>
        <body name="24" pos="0.39934169830041188 -0.39948802245969245 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-3.202902717540855e-06 4.1538445359863862e-06 -0 0.29930423456932453 -0.38816766196318842 0" size="0.081029252728502782"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="158.95745175557147"/>
    <motor name="2_joint" joint="2_joint" gear="145.06592662709664"/>
    <motor name="3_joint" joint="3_joint" gear="200.87741572314238"/>
    <motor name="4_joint" joint="4_joint" gear="179.63600672953351"/>
    <motor name="11_joint" joint="11_joint" gear="126.35721695581395"/>
    <motor name="12_joint" joint="12_joint" gear="130.13442311962609"/>
    <motor name="14_joint" joint="14_joint" gear="133.686484653793"/>
    <motor name="21_joint" joint="21_joint" gear="129.65474302974354"/>
    <motor name="22_joint" joint="22_joint" gear="97.830944896842595"/>
    <motor name="24_joint" joint="24_joint" gear="148.13842952614024"/>
    <motor name="111_joint" joint="111_joint" gear="161.98134274429532"/>
    <motor name="114_joint" joint="114_joint" gear="138.46189579552089"/>
    <motor name="211_joint" joint="211_joint" gear="129.25968539148835"/>
    <motor name="112_joint" joint="112_joint" gear="162.30789213576062"/>
    <motor name="214_joint" joint="214_joint" gear="179.66219405158415"/>
    <motor name="121_joint" joint="121_joint" gear="174.75940791289781"/>
    <motor name="212_joint" joint="212_joint" gear="165.90232112102893"/>
    <motor name="221_joint" joint="221_joint" gear="177.45260938142718"/>
  </actuator>
</mujoco>