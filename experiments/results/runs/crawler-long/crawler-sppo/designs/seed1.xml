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
        <geom name="1_geom" type="capsule" fromto="-1.6232878293201601e-05 -1.7859091862813302e-05 -0 0.37976712612999464 0.41781228624578759 0" size="0.082121380025903232"/>
        <body name="11" pos="0.37976712612999464 0.41781228624578759 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-8.2118136733743477e-06 -8.7644337464193132e-06 -0 0.40081165213190184 0.42778456862616876 0" size="0.080645269719996637"/>
          <body name="111" pos="0.40081165213190184 0.42778456862616876 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.0016917585257928038 -0.0016818881331983444 -0 0.40506454502288913 0.40270123724313467 0" size="0.077774763081965681"/>
          </body>
          <body name="211" pos="0.40081165213190184 0.42778456862616876 0">
            <joint name="211_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="211_geom" type="capsule" fromto="-4.1519796111769647e-07 -4.5227937208250643e-07 -0 0.40370404888325484 0.43975893630249763 0" size="0.081763638399326682"/>
          </body>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="1.2194906881738866e-05 -1.3842019923649265e-05 -0 -0.32982310430633743 0.37437087674073255 0" size="0.083327548490591985"/>
        <body name="12" pos="-0.32982310430633743 0.37437087674073255 0">
          <joint name="12_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="12_geom" type="capsule" fromto="0.00019140377703956798 -0.00018181823567506186 -0 -0.4341640161528566 0.4124209910141573 0" size="0.079563451664905624"/>
        </body>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="7.3425332278310033e-05 7.0562504591723216e-05 -0 -0.41948679166815567 -0.40313115031003238 0" size="0.081660002586643438"/>
        <body name="13" pos="-0.41948679166815567 -0.40313115031003238 0">
          <joint name="13_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="13_geom" type="capsule" fromto="0.00033940856165411121 0.00036053495595522191 -0 -0.38837772745924276 -0.41255219426728679 0" size="0.077900961791007597"/>
          <body name="113" pos="-0.38837772745924276 -0.41255219426728679 0">
            <joint name="113_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="113_geom" type="capsule" fromto="0.0005722549568436525 0.00050166505427437329 -0 -0.38582008388038291 -0.33822765710507702 0" size="0.077878099142790688"/>
          </body>
        </body>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-0.00049823280998414208 0.00056290229470760337 -0 0.39468799798089749 -0.44591760178152146 0" size="0.082040417648101993"/>
        <body name="14" pos="0.39468799798089749 -0.44591760178152146 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-0.00083482066909427619 0.00086505780583060756 -0 0.40309179521967686 -0.41769174725796809 0" size="0.084555373907741455"/>
          <body name="114" pos="0.40309179521967686 -0.41769174725796809 0">
            <joint name="114_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="114_geom" type="capsule" fromto="-0.00023342167054264185 0.00023071757928237464 -0 0.42867102310391458 -0.4237050507312109 0" size="0.075975258459923159"/>
          </body>
        </body>
        <body name="24" pos="0.39468799798089749 -0.44591760178152146 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-0.00070782401381004536 0.00085000882134009584 -0 0.3626464429792694 -0.43549338471965299 0" size="0.083713661259681382"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="131.56070106401535"/>
    <motor name="2_joint" joint="2_joint" gear="104.21586690875831"/>
    <motor name="3_joint" joint="3_joint" gear="138.04924049663481"/>
    <motor name="4_joint" joint="4_joint" gear="123.68823255865469"/>
    <motor name="11_joint" joint="11_joint" gear="161.29883136476801"/>
    <motor name="12_joint" joint="12_joint" gear="121.54944804087481"/>
    <motor name="13_joint" joint="13_joint" gear="93.936810420166438"/>
    <motor name="14_joint" joint="14_joint" gear="161.25762101038566"/>
    <motor name="24_joint" joint="24_joint" gear="141.85897412815288"/>
    <motor name="111_joint" joint="111_joint" gear="127.25401280939678"/>
    <motor name="211_joint" joint="211_joint" gear="102.86334899569316"/>
    <motor name="113_joint" joint="113_joint" gear="105.83346172677386"/>
    <motor name="114_joint" joint="114_joint" gear="98.593165248176973"/>
  </actuator>
</mujoco>