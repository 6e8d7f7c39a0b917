// One axis of the rig: the mooring drive's set point from the FEM force, the environmental
// drive's from its sine, and the axis' trips. The logic of SurgeForce and DriveCommandsLeft/
// Right of the 1-DOF rig (../st, thesis C.2-C.6, with the corrections noted there): the
// mooring drive sits on the axis' negative side, the environmental drive on its positive
// side; the mooring drive balances the environmental spring at rest, not its wave force.
FUNCTION_BLOCK FB_Axis
VAR_INPUT
    Pos : LREAL; // floater along the axis (m)
    PosMooring : DINT; // counts, 1e-7 m per bit
    PosEnv : DINT;
    RingMooring : REAL; // N
    RingEnv : REAL;
    StatusMooring : UINT;
    StatusEnv : UINT;
    ForceTarget : LREAL; // N, model scale, along +axis
    EnvSetPoint : LREAL; // counts
    Ramp : LREAL; // 0..1
    bCalibrate : BOOL;
    CauseBase : INT; // 0 surge, 10 sway
END_VAR
VAR_OUTPUT
    TargetMooring : DINT;
    TargetEnv : DINT;
    SumMooring : LREAL; // the springs' mooring force now (N)
END_VAR
VAR
    springstiff : LREAL := 95.8; // the correction gain of SurgeForce (C.6)
    k1 : LREAL := 60.9; // N/m, measured (thesis 6)
    k2 : LREAL := 60.9;
    offset1 : LREAL := 0.3335; // m, pre-elongations, calibrated against the rings
    offset2 : LREAL := 0.3335;
    MaxLimitMooring : LREAL := 4000000; // counts (C.2)
    MaxLimitEnv : LREAL := 3500000; // counts (C.4)
    AxisLimit : LREAL := 0.4; // m (thesis 5.2.3)
    x1, x2, Fx1, Fx2, Fx2Base, dx, motorpos, EnvPos0 : LREAL;
    startEdge : R_TRIG;
END_VAR
x1 := Pos - DINT_TO_LREAL(PosMooring) * EXPT(10, -7);
x2 := DINT_TO_LREAL(PosEnv) * EXPT(10, -7) - Pos;
IF bCalibrate THEN
    offset1 := RingMooring / k1 - x1;
    offset2 := RingEnv / k2 - x2;
END_IF
Fx1 := k1 * (x1 + offset1);
Fx2 := k2 * (x2 + offset2);
startEdge(CLK := startRTHMT);
IF startEdge.Q THEN
    EnvPos0 := DINT_TO_LREAL(PosEnv) * EXPT(10, -7);
END_IF
Fx2Base := Fx2 - k2 * (DINT_TO_LREAL(PosEnv) * EXPT(10, -7) - EnvPos0);
SumMooring := Fx2Base - Fx1;
dx := Ramp * (ForceTarget - SumMooring) / springstiff;
motorpos := (DINT_TO_LREAL(PosMooring) * EXPT(10, -7) + dx) * EXPT(10, 7);

IF StatusMooring.3 THEN
    IF runRTHMT THEN
        TargetMooring := LREAL_TO_DINT(motorpos);
    ELSE
        TargetMooring := PosMooring; // hold where it is
    END_IF
END_IF
IF StatusEnv.3 THEN
    TargetEnv := LREAL_TO_DINT(EnvSetPoint);
END_IF

IF runRTHMT AND ABS(motorpos) > MaxLimitMooring AND NOT bTrip THEN
    bTrip := TRUE;
    TripCause := CauseBase + 1;
END_IF
IF ABS(EnvSetPoint) > MaxLimitEnv AND NOT bTrip THEN
    bTrip := TRUE;
    TripCause := CauseBase + 2;
END_IF
IF startRTHMT AND ABS(Pos) > AxisLimit AND NOT bTrip THEN
    bTrip := TRUE;
    TripCause := CauseBase + 5;
END_IF
END_FUNCTION_BLOCK
