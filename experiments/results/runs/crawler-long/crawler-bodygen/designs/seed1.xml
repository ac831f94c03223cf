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
        <geom name="1_geom" type="capsule" fromto="-9.7050939011143379e-05 -0.00010963426468862525 -0 0.36789798109963756 0.41559849960500994 0" size="0.08209240850412354"/>
        <body name="11" pos="0.36789798109963756 0.41559849960500994 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-7.339834773478467e-05 -7.750791257430844e-05 -0 0.38807936054884773 0.40980787821002385 0" size="0.082138372965685949"/>
          <body name="111" pos="0.38807936054884773 0.40980787821002385 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.0019076535710725543 -0.0017990724268838324 -0 0.42514304996532304 0.40094446406423434 0" size="0.075617598394711202"/>
          </body>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="1.478490359405939e-05 -1.6850980487957514e-05 -0 -0.3546834025600174 0.40424768805003986 0" size="0.081142973645895289"/>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="0.0001327299584584223 0.00013260988262145255 -0 -0.40722804574839933 -0.40685964174225986 0" size="0.081467924153793239"/>
        <body name="13" pos="-0.40722804574839933 -0.40685964174225986 0">
          <joint name="13_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="13_geom" type="capsule" fromto="0.00054085720897096169 0.00061756703877318309 -0 -0.36757407038779849 -0.41970713603151005 0" size="0.076999488240459948"/>
        </body>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-4.9401244738514512e-05 5.0689714928141158e-05 -0 0.40591019773199033 -0.41649704007192395 0" size="0.081543409276321255"/>
        <body name="14" pos="0.40591019773199033 -0.41649704007192395 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-0.00042972726985166643 0.0004597407921716817 -0 0.37624065179473498 -0.40251849821634156 0" size="0.084375704725678569"/>
          <body name="114" pos="0.37624065179473498 -0.40251849821634156 0">
            <joint name="114_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="114_geom" type="capsule" fromto="-0.00038951851899076415 0.00035705730312192365 -0 0.44778560117143862 -0.41046859478045561 0" size="0.068870988468537425"/>
          </body>
        </body>
        <body name="24" pos="0.40591019773199033 -0.41649704007192395 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-0.0016881587816041873 0.0019735887253065714 -0 0.34817418372948783 -0.40704266147190449 0" size="0.083255803610997353"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="136.04747214470245"/>
    <motor name="2_joint" joint="2_joint" gear="106.06819064314176"/>
    <motor name="3_joint" joint="3_joint" gear="145.07554791053502"/>
    <motor name="4_joint" joint="4_joint" gear="135.99024696840002"/>
    <motor name="11_joint" joint="11_joint" gear="174.83660008314527"/>
    <motor name="14_joint" joint="14_joint" gear="159.27958564858349"/>
    <motor name="24_joint" joint="24_joint" gear="154.39508443058367"/>
    <motor name="13_joint" joint="13_joint" gear="99.139548396227241"/>
    <motor name="111_joint" joint="111_joint" gear="150.72141666825124"/>
    <motor name="114_joint" joint="114_joint" gear="107.28443760326837"/>
  </actuator>
</mujoco>