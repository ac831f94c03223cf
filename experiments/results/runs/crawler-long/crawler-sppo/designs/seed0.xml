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
        <geom name="1_geom" type="capsule" fromto="-0.00031968053803480364 -0.00036173524293177785 -0 0.39481165946201391 0.44675003497473287 0" size="0.082726526148571289"/>
        <body name="11" pos="0.39481165946201391 0.44675003497473287 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-0.00019191512310794611 -0.0001845619202372853 -0 0.39298454840674335 0.37792739677287002 0" size="0.080825821781009041"/>
          <body name="111" pos="0.39298454840674335 0.37792739677287002 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.0026824305666631083 -0.0031728147776042895 -0 0.37568412364149895 0.44436420983819169 0" size="0.07929624549599909"/>
          </body>
          <body name="211" pos="0.39298454840674335 0.37792739677287002 0">
            <joint name="211_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="211_geom" type="capsule" fromto="-9.9575307938334738e-06 -1.0145826074590997e-05 -0 0.41886486024137826 0.42678552632733746 0" size="0.082160290337440739"/>
          </body>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="0.00011983299485462372 -0.00013383407071160789 -0 -0.41050427786662169 0.45846687398632724 0" size="0.079195625914675188"/>
        <body name="12" pos="-0.41050427786662169 0.45846687398632724 0">
          <joint name="12_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="12_geom" type="capsule" fromto="0.0010407871201174583 -0.0013462284491656538 -0 -0.36461710652550211 0.47162182579824663 0" size="0.079596033902107899"/>
          <body name="112" pos="-0.36461710652550211 0.47162182579824663 0">
            <joint name="112_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="112_geom" type="capsule" fromto="0.00012600029240984737 -0.00013428538912562215 -0 -0.38958132567708326 0.41519808338583075 0" size="0.077261158784996675"/>
          </body>
          <body name="212" pos="-0.36461710652550211 0.47162182579824663 0">
            <joint name="212_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="212_geom" type="capsule" fromto="0.00016091549762605814 -0.00014329717546546656 -0 -0.44239172126413662 0.39395511956078377 0" size="0.077795047306582002"/>
          </body>
        </body>
        <body name="22" pos="-0.41050427786662169 0.45846687398632724 0">
          <joint name="22_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="22_geom" type="capsule" fromto="0.000126984866574454 -0.00012821216766384773 -0 -0.43535465005947066 0.43956232653859928 0" size="0.084499881467671234"/>
          <body name="122" pos="-0.43535465005947066 0.43956232653859928 0">
            <joint name="122_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="122_geom" type="capsule" fromto="0.00043941988753723525 -0.00044423583988906858 -0 -0.39350944259374437 0.39782222583200277 0" size="0.07724783787091577"/>
          </body>
          <body name="222" pos="-0.43535465005947066 0.43956232653859928 0">
            <joint name="222_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="222_geom" type="capsule" fromto="8.0717529692168975e-06 -8.9499965151248874e-06 -0 -0.40051485481496796 0.44409269814379404 0" size="0.079238920462316342"/>
          </body>
        </body>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="1.0211428858174622e-05 8.3780828505219194e-06 -0 -0.42278229876445322 -0.34687654156715941 0" size="0.075694133617673298"/>
        <body name="13" pos="-0.42278229876445322 -0.34687654156715941 0">
          <joint name="13_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="13_geom" type="capsule" fromto="1.7633751216948273e-06 1.5600439510730682e-06 -0 -0.39023750269152746 -0.34524001618592381 0" size="0.083712751569116575"/>
          <body name="113" pos="-0.39023750269152746 -0.34524001618592381 0">
            <joint name="113_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="113_geom" type="capsule" fromto="0.00042709005321310306 0.00032773179967145112 -0 -0.41016241939186121 -0.31474221151626458 0" size="0.081379233432103293"/>
          </body>
        </body>
        <body name="23" pos="-0.42278229876445322 -0.34687654156715941 0">
          <joint name="23_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="23_geom" type="capsule" fromto="0.00096064779549514417 0.00082230914640783878 -0 -0.36217269981147615 -0.31001780780717231 0" size="0.085065461245757298"/>
        </body>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-0.000301563970624608 0.00029474153399372972 -0 0.39656560534763963 -0.38759389792892396 0" size="0.075560495500782088"/>
        <body name="14" pos="0.39656560534763963 -0.38759389792892396 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-0.00061882850046265394 0.00056210482073929392 -0 0.41043394798706889 -0.37281233909897321 0" size="0.085776639961595708"/>
          <body name="114" pos="0.41043394798706889 -0.37281233909897321 0">
            <joint name="114_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="114_geom" type="capsule" fromto="-3.3281569971102808e-05 3.574497591498158e-05 -0 0.38661193974370467 -0.41522784191316547 0" size="0.076472085252385552"/>
          </body>
          <body name="214" pos="0.41043394798706889 -0.37281233909897321 0">
            <joint name="214_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="214_geom" type="capsule" fromto="-0.00014268859274222938 0.00014807520025038388 -0 0.41913971722384069 -0.43496257386832637 0" size="0.075701119563937297"/>
          </body>
        </body>
        <body name="24" pos="0.39656560534763963 -0.38759389792892396 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-1.1782430159081871e-06 1.3530313191447764e-06 -0 0.31808214112178745 -0.36526853389975306 0" size="0.081943716465156385"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="161.00877768052464"/>
    <motor name="2_joint" joint="2_joint" gear="139.5049992741948"/>
    <motor name="3_joint" joint="3_joint" gear="214.52720910105657"/>
    <motor name="4_joint" joint="4_joint" gear="191.79101131399747"/>
    <motor name="11_joint" joint="11_joint" gear="116.48247731147292"/>
    <motor name="12_joint" joint="12_joint" gear="131.45169896403792"/>
    <motor name="14_joint" joint="14_joint" gear="119.27433201352549"/>
    <motor name="22_joint" joint="22_joint" gear="91.394822680439304"/>
    <motor name="24_joint" joint="24_joint" gear="153.29476420533948"/>
    <motor name="111_joint" joint="111_joint" gear="157.89466856866443"/>
    <motor name="112_joint" joint="112_joint" gear="170.28497491368915"/>
    <motor name="114_joint" joint="114_joint" gear="152.59208015979451"/>
    <motor name="13_joint" joint="13_joint" gear="127.27664859935092"/>
    <motor name="211_joint" joint="211_joint" gear="140.75663986052052"/>
    <motor name="212_joint" joint="212_joint" gear="184.90722964878512"/>
    <motor name="122_joint" joint="122_joint" gear="157.93378082454129"/>
    <motor name="23_joint" joint="23_joint" gear="143.73254072721591"/>
    <motor name="222_joint" joint="222_joint" gear="176.9333899100684"/>
    <motor name="214_joint" joint="214_joint" gear="189.37811404505405"/>
    <motor name="113_joint" joint="113_joint" gear="183.61350666780424"/>
  </actuator>
</mujoco>