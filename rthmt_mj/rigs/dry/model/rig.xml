<mujoco model="rthmt_dry_rig">
  <!-- One-degree-of-freedom dry RTHMT rig: a carriage (the floater) between two position
       controlled linear drives, each joined to it by one spring [5.2.3, 6, fig 5.8].
       x is along the rail, positive towards the right drive. Home keyframe: carriage at 0,
       springs at 0.435 m (middle of their 0.17-0.70 m linear range [6]).
       Numbers without a thesis section are assumptions, explained in models/README.md. -->
  <include file="../../common/rig_defaults.xml"/>
  <compiler angle="radian" autolimits="true"/>
  <!-- 0.5 ms physics step: half the 1 ms PLC cycle [6.2.6]; implicitfast integrates the
       drives' stiff velocity loop damping stably. -->
  <option timestep="0.0005" integrator="implicitfast" gravity="0 0 -9.81"/>

  <worldbody>
    <light name="key_light" pos="0 -2 3" dir="0 0.5 -1"/>
    <!-- 3 m rail [5.2.3] -->
    <geom name="rail" type="box" size="1.5 0.03 0.02" pos="0 0 -0.05" rgba="0.5 0.5 0.55 1"
          contype="0" conaffinity="0"/>
    <!-- Mechanical end stoppers at the rail ends, each with a 3 cm piston [6.4]; the piston is
         modelled by the joint limit margins below. -->
    <geom name="end_stop_left" type="box" size="0.02 0.05 0.05" pos="-1.52 0 0" rgba="0.7 0.1 0.1 1"
          contype="0" conaffinity="0"/>
    <geom name="end_stop_right" type="box" size="0.02 0.05 0.05" pos="1.52 0 0" rgba="0.7 0.1 0.1 1"
          contype="0" conaffinity="0"/>

    <body name="drive_left" pos="-0.635 0 0">
      <!-- forcer of the AL3806 and its wagon plate: 3.0 kg [assumption, models/README.md] -->
      <inertial pos="0 0 0" mass="3.0" diaginertia="0.006 0.01 0.01"/>
      <!-- travel from the left rail end to 0.1 m short of the carriage; the last 3 cm before
           each end is the piston of the end stopper [6.4] -->
      <joint name="drive_left_slide" class="wagon" range="-0.845 0.35" margin="0.03"
             frictionloss="5.0"/>
      <geom name="drive_left_wagon" class="wagon" size="0.1 0.06 0.03" rgba="0.1 0.3 0.8 1"/>
      <site name="drive_left_hook" class="hook" pos="0.1 0 0.04"/>
    </body>

    <body name="carriage" pos="0 0 0">
      <!-- 15 kg carriage with its mass, the most it could carry [8.1.2] -->
      <inertial pos="0 0 0" mass="15.0" diaginertia="0.06 0.1 0.1"/>
      <!-- surge range +-0.4 m [5.2.3]; stoppers 5 cm beyond it [assumption] -->
      <!-- kinetic friction 3.40 N at 15 kg [table 8.1]; the static 2.81 N is the
           carriage_stiction actuator -->
      <joint name="carriage_slide" class="wagon" range="-0.45 0.45" margin="0.03"
             frictionloss="3.40"/>
      <geom name="carriage_wagon" class="wagon" size="0.1 0.08 0.04" rgba="0.9 0.5 0.1 1"/>
      <site name="carriage_hook_left" class="hook" pos="-0.1 0 0.04"/>
      <site name="carriage_hook_right" class="hook" pos="0.1 0 0.04"/>
    </body>

    <body name="drive_right" pos="0.635 0 0">
      <inertial pos="0 0 0" mass="3.0" diaginertia="0.006 0.01 0.01"/>
      <joint name="drive_right_slide" class="wagon" range="-0.35 0.845" margin="0.03"
             frictionloss="5.0"/>
      <geom name="drive_right_wagon" class="wagon" size="0.1 0.06 0.03" rgba="0.1 0.6 0.3 1"/>
      <site name="drive_right_hook" class="hook" pos="-0.1 0 0.04"/>
    </body>
  </worldbody>

  <tendon>
    <!-- springlength = hook distance at home (0.435 m) minus the pre-elongation at home,
         0.3335 m, the mean of the PLC's springOffset1 = 0.312 m and springOffset2 = 0.355 m
         [C.6]; both springs are alike [6] -->
    <spatial name="spring_left" class="spring" springlength="0.1015">
      <site site="drive_left_hook"/>
      <site site="carriage_hook_left"/>
    </spatial>
    <spatial name="spring_right" class="spring" springlength="0.1015">
      <site site="carriage_hook_right"/>
      <site site="drive_right_hook"/>
    </spatial>
  </tendon>

  <actuator>
    <!-- The AL3806 forcers on their AX5000 drives [5, 6.5]. The position (Kv) and velocity (Kp)
         loops act as force = K (ctrl - x) - C v, so that implicitfast integrates the stiff
         velocity loop implicitly. The actuator state (dyntype integrator) is the drive's
         reference position and ctrl its rate, which interpolates the 1 ms set points linearly
         as the AX5000 fine interpolation does. rthmt_mj/rig/drive.py sets K = Kf Kp Kv and
         C = Kf Kp from the tuning, adds the velocity integral through the reference, and
         switches torque off by zeroing them. forcerange is the peak force, 1400 N [5], lowered to the continuous 287 N by the
         drive's I2t model. -->
    <general name="drive_left_motor" joint="drive_left_slide" dyntype="integrator" gaintype="fixed" gainprm="0"
             biastype="affine" biasprm="0 0 0" forcelimited="true" forcerange="-1400 1400"/>
    <general name="drive_right_motor" joint="drive_right_slide" dyntype="integrator" gaintype="fixed" gainprm="0"
             biastype="affine" biasprm="0 0 0" forcelimited="true" forcerange="-1400 1400"/>
    <!-- Static friction of the carriage, 2.81 N [table 8.1]: an elastic anchor (pre-sliding
         stiffness) engaged while the carriage sticks, released when its elastic force passes
         the static limit (rthmt_mj/rig/friction.py). -->
    <general name="carriage_stiction" joint="carriage_slide" gaintype="fixed" gainprm="0"
             biastype="affine" biasprm="0 0 0"/>
  </actuator>

  <sensor>
    <jointpos name="carriage_position" joint="carriage_slide"/>
    <jointvel name="carriage_velocity" joint="carriage_slide"/>
    <jointpos name="drive_left_position" joint="drive_left_slide"/>
    <jointpos name="drive_right_position" joint="drive_right_slide"/>
    <tendonpos name="spring_left_length" tendon="spring_left"/>
    <tendonpos name="spring_right_length" tendon="spring_right"/>
  </sensor>

  <keyframe>
    <key name="home" qpos="0 0 0"/>
  </keyframe>
</mujoco>
