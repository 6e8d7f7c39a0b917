<mujoco model="rthmt_hull_in_water">
  <!-- The RTHMT rig with a floating hull in a basin instead of the carriage on its rail: the
       thesis' next step [9, 10]. A Froude-scaled semi-submersible at lambda = 60, mass 406 kg
       after table 5.1, draught 25 m / 60 = 0.417 m [4, table B.1], joined by the same two
       60.9 N/m springs to the same two drives, which run on a rail above the water.
       Still water at z = 0. The hull moves in surge, heave and pitch (the motions head waves
       excite; sway, roll and yaw are neither excited nor restrained by springs along x).
       Hydrostatics, added mass, drag and waves are rthmt_mj/water: it reads the members
       below (column_*, pontoon_*) from this file, so the geometry lives here only.
       Hull dimensions are assumptions (the thesis gives draught and displacement only),
       explained in models/README.md. -->
  <include file="../../common/rig_defaults.xml"/>
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.0005" integrator="implicitfast" gravity="0 0 -9.81"/>

  <worldbody>
    <light name="key_light" pos="0 -3 4" dir="0 0.5 -1"/>
    <!-- basin: still water surface and floor (5 m deep = 300 m / 60 [assumption, docs/rig-facts.md]) -->
    <geom name="water_surface" type="box" size="3 1.5 0.0005" pos="0 0 0" rgba="0.2 0.45 0.8 0.25"
          contype="0" conaffinity="0" group="3"/>
    <geom name="basin_floor" type="box" size="3 1.5 0.01" pos="0 0 -5.01" rgba="0.6 0.55 0.45 1"
          contype="0" conaffinity="0" group="3"/>
    <!-- rail for the two drives on a gantry above the water, at the height of the deck hooks -->
    <geom name="rail" type="box" size="2.2 0.03 0.02" pos="0 1.2 0.21" rgba="0.5 0.5 0.55 1"
          contype="0" conaffinity="0"/>

    <body name="drive_left" pos="-1.395 0 0.26">
      <inertial pos="0 0 0" mass="3.0" diaginertia="0.006 0.01 0.01"/>
      <joint name="drive_left_slide" class="wagon" range="-0.845 0.35" margin="0.03"
             frictionloss="5.0"/>
      <geom name="drive_left_wagon" class="wagon" size="0.1 0.06 0.03" rgba="0.1 0.3 0.8 1"/>
      <site name="drive_left_hook" class="hook" pos="0.1 0 0.04"/>
    </body>

    <!-- The hull. Body origin on the still-water line at the design draught; keel at -0.417.
         Columns: 4 x diameter 0.32 m (19.2 m full scale) at +-0.7 m (84 m spacing), from the
         pontoon top to the deck; ring pontoon 0.3 m wide, 0.2 m high (18 m x 12 m). Displaced
         volume at 0.417 m draught: 0.336 m3 pontoons + 0.0698 m3 columns = 0.4058 m3, i.e.
         405.8 kg of fresh water for 406 kg of hull. -->
    <body name="hull" pos="0 0 0">
      <!-- 406 kg [table 5.1, lambda 60]; centre of gravity 0.35 m above the keel and radii of
           gyration 0.6 / 0.6 / 0.65 m [assumptions, typical of semi-submersibles] -->
      <inertial pos="0 0 -0.067" mass="406" diaginertia="146.2 146.2 171.5"/>
      <joint name="hull_surge" type="slide" axis="1 0 0" limited="false" damping="0"/>
      <joint name="hull_heave" type="slide" axis="0 0 1" limited="false" damping="0"/>
      <joint name="hull_pitch" type="hinge" axis="0 1 0" limited="false" damping="0"/>
      <geom name="column_fl" type="cylinder" size="0.16 0.2335" pos="0.7 0.7 0.0165" rgba="0.85 0.85 0.8 1" contype="0" conaffinity="0"/>
      <geom name="column_fr" type="cylinder" size="0.16 0.2335" pos="0.7 -0.7 0.0165" rgba="0.85 0.85 0.8 1" contype="0" conaffinity="0"/>
      <geom name="column_al" type="cylinder" size="0.16 0.2335" pos="-0.7 0.7 0.0165" rgba="0.85 0.85 0.8 1" contype="0" conaffinity="0"/>
      <geom name="column_ar" type="cylinder" size="0.16 0.2335" pos="-0.7 -0.7 0.0165" rgba="0.85 0.85 0.8 1" contype="0" conaffinity="0"/>
      <!-- pontoons along x run the full length (1.7 m); those along y fit between them (1.1 m) -->
      <geom name="pontoon_port" type="box" size="0.85 0.15 0.1" pos="0 0.7 -0.317" rgba="0.7 0.3 0.2 1" contype="0" conaffinity="0"/>
      <geom name="pontoon_starboard" type="box" size="0.85 0.15 0.1" pos="0 -0.7 -0.317" rgba="0.7 0.3 0.2 1" contype="0" conaffinity="0"/>
      <geom name="pontoon_fore" type="box" size="0.15 0.55 0.1" pos="0.7 0 -0.317" rgba="0.7 0.3 0.2 1" contype="0" conaffinity="0"/>
      <geom name="pontoon_aft" type="box" size="0.15 0.55 0.1" pos="-0.7 0 -0.317" rgba="0.7 0.3 0.2 1" contype="0" conaffinity="0"/>
      <geom name="deck" type="box" size="0.86 0.86 0.025" pos="0 0 0.275" rgba="0.6 0.6 0.6 1" contype="0" conaffinity="0"/>
      <site name="hull_hook_left" class="hook" pos="-0.86 0 0.30"/>
      <site name="hull_hook_right" class="hook" pos="0.86 0 0.30"/>
    </body>

    <body name="drive_right" pos="1.395 0 0.26">
      <inertial pos="0 0 0" mass="3.0" diaginertia="0.006 0.01 0.01"/>
      <joint name="drive_right_slide" class="wagon" range="-0.35 0.845" margin="0.03"
             frictionloss="5.0"/>
      <geom name="drive_right_wagon" class="wagon" size="0.1 0.06 0.03" rgba="0.1 0.6 0.3 1"/>
      <site name="drive_right_hook" class="hook" pos="-0.1 0 0.04"/>
    </body>
  </worldbody>

  <tendon>
    <!-- the dry rig's springs (rthmt_mj/rigs/dry/model/rig.xml), hooked to the deck edges -->
    <spatial name="spring_left" class="spring" springlength="0.1015">
      <site site="drive_left_hook"/>
      <site site="hull_hook_left"/>
    </spatial>
    <spatial name="spring_right" class="spring" springlength="0.1015">
      <site site="hull_hook_right"/>
      <site site="drive_right_hook"/>
    </spatial>
  </tendon>

  <actuator>
    <!-- the drives exactly as in rthmt_mj/rigs/dry/model/rig.xml -->
    <general name="drive_left_motor" joint="drive_left_slide" dyntype="integrator" gaintype="fixed" gainprm="0"
             biastype="affine" biasprm="0 0 0" forcelimited="true" forcerange="-1400 1400"/>
    <general name="drive_right_motor" joint="drive_right_slide" dyntype="integrator" gaintype="fixed" gainprm="0"
             biastype="affine" biasprm="0 0 0" forcelimited="true" forcerange="-1400 1400"/>
    <!-- The friction model's anchor (rthmt_mj/rig/friction.py) on the hull's surge, as on the
         carriage; in free water its limits are zero (scenarios/*in_water*.toml), and a
         scenario may give it a tow guide's friction. -->
    <general name="hull_stiction" joint="hull_surge" gaintype="fixed" gainprm="0"
             biastype="affine" biasprm="0 0 0"/>
  </actuator>

  <sensor>
    <jointpos name="hull_surge_position" joint="hull_surge"/>
    <jointvel name="hull_surge_velocity" joint="hull_surge"/>
    <jointpos name="hull_heave_position" joint="hull_heave"/>
    <jointpos name="hull_pitch_angle" joint="hull_pitch"/>
    <jointpos name="drive_left_position" joint="drive_left_slide"/>
    <jointpos name="drive_right_position" joint="drive_right_slide"/>
    <tendonpos name="spring_left_length" tendon="spring_left"/>
    <tendonpos name="spring_right_length" tendon="spring_right"/>
  </sensor>

  <keyframe>
    <!-- floating at the design draught, level, springs at their home length -->
    <key name="home" qpos="0 0 0 0 0"/>
  </keyframe>
</mujoco>
