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
        <geom name="1_geom" type="capsule" fromto="-6.9780655141536967e-05 -8.2754466599638607e-05 -0 0.35270154548636778 0.4182767875479374 0" size="0.08172278288455366"/>
        <body name="11" pos="0.35270154548636778 0.4182767875479374 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-3.1569855485496911e-05 -3.2553576223774274e-05 -0 0.40354904734520536 0.41612368731997251 0" size="0.082239217863110073"/>
          <body name="111" pos="0.40354904734520536 0.41612368731997251 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.0021754393417688111 -0.0020083411881848434 -0 0.43298927769810636 0.39973084229343003 0" size="0.076842093514551846"/>
          </body>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="3.1049361553223511e-05 -3.5058700889663333e-05 -0 -0.34826023536788464 0.39323035362892478 0" size="0.082792622801578258"/>
        <body name="12" pos="-0.34826023536788464 0.39323035362892478 0">
          <joint name="12_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="12_geom" type="capsule" fromto="7.6980139491065425e-05 -7.1355119050888353e-05 -0 -0.42321127073082343 0.39228677430729475 0" size="0.080704344514456794"/>
        </body>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="0.00037065480315223986 0.00037787402362450339 -0 -0.39811177597701269 -0.4058657741956786 0" size="0.083425576064690393"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-4.9077316305881875e-05 5.4928604783856404e-05 -0 0.386169927498488 -0.43221139466488545 0" size="0.083275598488062638"/>
        <body name="14" pos="0.386169927498488 -0.43221139466488545 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-3.9354886434489216e-05 4.2979622950409528e-05 -0 0.38252753659478533 -0.41775979504757627 0" size="0.085012845565562406"/>
          <body name="114" pos="0.38252753659478533 -0.41775979504757627 0">
            <joint name="114_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="114_geom" type="capsule" fromto="-0.00055625988074609327 0.00050328885933262184 -0 0.4589276105914013 -0.41522526007267546 0" size="0.070565439153080473"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="132.08884927334725"/>
    <motor name="2_joint" joint="2_joint" gear="101.86205949761958"/>
    <motor name="3_joint" joint="3_joint" gear="148.9395243561718"/>
    <motor name="4_joint" joint="4_joint" gear="129.55908952767123"/>
    <motor name="11_joint" joint="11_joint" gear="169.29596442212721"/>
    <motor name="14_joint" joint="14_joint" gear="155.28818065634144"/>
    <motor name="12_joint" joint="12_joint" gear="134.54697265081415"/>
    <motor name="111_joint" joint="111_joint" gear="148.33241036060119"/>
    <motor name="114_joint" joint="114_joint" gear="113.34531384024923"/>
  </actuator>
</mujoco>