// One axis of the rig: the mooring drive's set point from the FEM force, the environmental
// drive's from its sine, and the axis' trips. The logic of SurgeForce and DriveCommandsLeft/
// Right of the 1-DOF rig (../st, thesis C.2-C.6, with the corrections noted there): the
// mooring drive sits on the axis' negative side, the environmental drive on its positive
// side; the mooring drive balances the environmental spring at rest, not its wave force.
FUNCTION_BLOCK FB_Axis
VAR_INPUT
    Pos : LREAL; // floater along the axis (m)
    PosMooring : DINT; // actual position, 20 000 bit per mm (C.6 line 16)
    PosEnv : DINT;
    RingMooring : REAL; // N
    RingEnv : REAL;
    StatusMooring : UINT;
    StatusEnv : UINT;
    ForceTarget : LREAL; // N, model scale, along +axis
    EnvSetPoint : LREAL; // set point, 1e-7 m per bit (C.2-C.4)
    Ramp : LREAL; // 0..1
    bCalibrate : BOOL;
    CauseBase : INT; // 0 surge, 10 sway
END_VAR
VAR_OUTPUT
    TargetMooring : DINT;
    TargetEnv : DINT;
    SumMooring : LREAL; // the springs' mooring force now (N)
    // the pull towards -axis the mooring side must give (N): the environmental spring's base
    // force less the ramped FEM force; what a force-controlled mooring (the actuation
    // concepts, ../st_actuation/*2D.st) asks of its actuator
    MooringPull : LREAL;
END_VAR
VAR
    springstiff : LREAL := 95.8; // the correction gain of SurgeForce (C.6)
    k1 : LREAL := 60.9; // N/m, measured (thesis 6)
    k2 : LREAL := 60.9;
    offset1 : LREAL := 0.3335; // m, pre-elongations, calibrated against the rings
    offset2 : LREAL := 0.3335;
    // set points, 1e-7 m per bit (C.2, C.4); the twin writes them and the spring constants
    // from the scenario at start-up
    MaxLimitMooring : LREAL := 4000000; // counts (C.2)
    MaxLimitEnv : LREAL := 3500000; // counts (C.4)
    AxisLimit : LREAL := 0.4; // m (thesis 5.2.3)
    x1, x2, Fx1, Fx2, Fx2Base, dx, motorpos, EnvPos0 : LREAL;
    PosMooring_m, PosEnv_m : LREAL; // actual positions (m)
    startEdge : R_TRIG;
END_VAR
// a NaN force or position trips the rig (CauseBase + 8) and the set points hold
IF ForceTarget <> ForceTarget OR Pos <> Pos THEN
    IF NOT GVL.bTrip THEN
        GVL.TripCause := CauseBase + 8;
    END_IF
    GVL.bTrip := TRUE;
    RETURN;
END_IF
// actual positions count 20 000 bit per mm, set points 1e-7 m per bit (C.6: the 0.5)
PosMooring_m := 0.5 * DINT_TO_LREAL(PosMooring) * EXPT(10, -7);
PosEnv_m := 0.5 * DINT_TO_LREAL(PosEnv) * EXPT(10, -7);
x1 := Pos - PosMooring_m;
x2 := PosEnv_m - Pos;
IF bCalibrate THEN
    offset1 := RingMooring / k1 - x1;
    offset2 := RingEnv / k2 - x2;
END_IF
Fx1 := k1 * (x1 + offset1);
Fx2 := k2 * (x2 + offset2);
startEdge(CLK := GVL.startRTHMT);
IF startEdge.Q THEN
    EnvPos0 := PosEnv_m;
END_IF
Fx2Base := Fx2 - k2 * (PosEnv_m - EnvPos0);
SumMooring := Fx2Base - Fx1;
dx := Ramp * (ForceTarget - SumMooring) / springstiff;
motorpos := (PosMooring_m + dx) * EXPT(10, 7);
MooringPull := Fx2Base - Ramp * ForceTarget;
IF GVL.bMooringForceMode THEN
    // no position set point: the set-point check (CauseBase + 1) watches the drive's position
    motorpos := PosMooring_m * EXPT(10, 7);
END_IF

IF StatusMooring.3 THEN
    IF GVL.runRTHMT THEN
        TargetMooring := LREAL_TO_DINT(motorpos);
    ELSE
        TargetMooring := LREAL_TO_DINT(0.5 * DINT_TO_LREAL(PosMooring)); // hold where it is
    END_IF
END_IF
IF StatusEnv.3 THEN
    TargetEnv := LREAL_TO_DINT(EnvSetPoint);
END_IF

IF GVL.runRTHMT AND ABS(motorpos) > MaxLimitMooring AND NOT GVL.bTrip THEN
    GVL.bTrip := TRUE;
    GVL.TripCause := CauseBase + 1;
END_IF
IF ABS(EnvSetPoint) > MaxLimitEnv AND NOT GVL.bTrip THEN
    GVL.bTrip := TRUE;
    GVL.TripCause := CauseBase + 2;
END_IF
IF GVL.startRTHMT AND ABS(Pos) > AxisLimit AND NOT GVL.bTrip THEN
    GVL.bTrip := TRUE;
    GVL.TripCause := CauseBase + 5;
END_IF
END_FUNCTION_BLOCK
