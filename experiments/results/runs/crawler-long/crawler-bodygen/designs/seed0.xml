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
        <geom name="1_geom" type="capsule" fromto="-0.00041572892360217838 -0.00046529820465523081 -0 0.38961700502565288 0.43607284133798574 0" size="0.085143754422117551"/>
        <body name="11" pos="0.38961700502565288 0.43607284133798574 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-0.00083001793885976115 -0.00075644026537927339 -0 0.38140653577941286 0.34759641645662664 0" size="0.082125995635201038"/>
          <body name="111" pos="0.38140653577941286 0.34759641645662664 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.00026377156896642637 -0.0003100810417714791 -0 0.36823153114047891 0.43288068246536426 0" size="0.078699096692823128"/>
          </body>
          <body name="211" pos="0.38140653577941286 0.34759641645662664 0">
            <joint name="211_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="211_geom" type="capsule" fromto="-0.00036440149870241279 -0.00035715086284353987 -0 0.40601595625672759 0.39793730163485486 0" size="0.082970296772271884"/>
          </body>
        </body>
        <body name="21" pos="0.38961700502565288 0.43607284133798574 0">
          <joint name="21_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="21_geom" type="capsule" fromto="-0.00018091202844909614 -0.00021121714213279106 -0 0.37262127177760229 0.4350401728257467 0" size="0.084568835473503856"/>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="5.3953389789705751e-05 -5.9770763307354523e-05 -0 -0.41264950076204476 0.45714228031047877 0" size="0.079088337074911808"/>
        <body name="12" pos="-0.41264950076204476 0.45714228031047877 0">
          <joint name="12_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="12_geom" type="capsule" fromto="0.0004079001452601617 -0.000474451087472593 -0 -0.4024253071643018 0.46808300224756727 0" size="0.077625442602369116"/>
          <body name="112" pos="-0.4024253071643018 0.46808300224756727 0">
            <joint name="112_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="112_geom" type="capsule" fromto="1.1723697017237744e-07 -1.1879346223506577e-07 -0 -0.37642755595832145 0.38142518172572926 0" size="0.077475048423759241"/>
          </body>
          <body name="212" pos="-0.4024253071643018 0.46808300224756727 0">
            <joint name="212_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="212_geom" type="capsule" fromto="0.00036631196638841766 -0.00029814424441904189 -0 -0.43120617234684933 0.35096215859587465 0" size="0.081296672257215236"/>
          </body>
        </body>
        <body name="22" pos="-0.41264950076204476 0.45714228031047877 0">
          <joint name="22_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="22_geom" type="capsule" fromto="0.00038266089294863029 -0.00035004614320933877 -0 -0.44871946792345563 0.41047444885003759 0" size="0.084770891655155972"/>
        </body>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="1.6824811842090896e-06 1.5341665842505574e-06 -0 -0.40914874140082491 -0.37308133543281918 0" size="0.080416076395412567"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-0.00037849245877624 0.00039272239092260752 -0 0.40429426968109317 -0.41949425554957864 0" size="0.075810699518261859"/>
        <body name="14" pos="0.40429426968109317 -0.41949425554957864 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-0.0011666207402376047 0.0011781001036114248 -0 0.39493772582844455 -0.39882385052042585 0" size="0.084510355576282947"/>
          <body name="114" pos="0.39493772582844455 -0.39882385052042585 0">
            <joint name="114_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="114_geom" type="capsule" fromto="-2.6935956492294993e-08 3.18665904983885e-08 -0 0.37074489797600629 -0.43860985024042898 0" size="0.079542703328599529"/>
          </body>
        </body>
        <body name="24" pos="0.40429426968109317 -0.41949425554957864 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-5.2016203496614868e-05 7.0700796682938421e-05 -0 0.2877827930258301 -0.39115643531907279 0" size="0.081428462793038975"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="150.58681985799046"/>
    <motor name="2_joint" joint="2_joint" gear="141.21874302693197"/>
    <motor name="3_joint" joint="3_joint" gear="195.92121715599913"/>
    <motor name="4_joint" joint="4_joint" gear="181.29075426028848"/>
    <motor name="11_joint" joint="11_joint" gear="128.36317638818011"/>
    <motor name="12_joint" joint="12_joint" gear="123.50854532287588"/>
    <motor name="14_joint" joint="14_joint" gear="131.7357672959472"/>
    <motor name="21_joint" joint="21_joint" gear="127.90749198857702"/>
    <motor name="22_joint" joint="22_joint" gear="98.569879698635262"/>
    <motor name="24_joint" joint="24_joint" gear="156.4340012506938"/>
    <motor name="111_joint" joint="111_joint" gear="157.33617870672131"/>
    <motor name="112_joint" joint="112_joint" gear="170.78815048279588"/>
    <motor name="114_joint" joint="114_joint" gear="141.17650923178169"/>
    <motor name="211_joint" joint="211_joint" gear="131.23155432353417"/>
    <motor name="212_joint" joint="212_joint" gear="160.23045715256035"/>
  </actuator>
</mujoco>