// The gantry rig's one task: read both encoders, send the raft's position, make the FEM's
// force on each axis with its coil by placing its servo (FB_CoilServo), trip on the raft's
// travel, a set point beyond its limit or a FEM fault, and switch the servos.
PROGRAM GantryTask
VAR
    nBridgeCounts AT %I* : DINT;     // x encoder on the bridge: 10 um a count, counting up
    nRaftCounts AT %I* : DINT;       // y encoder on the raft: 5 um a count, counting down
    wXStatus AT %I* : WORD;          // bit 3: the servo follows its set point
    wYStatus AT %I* : WORD;
    nXActual AT %I* : DINT;          // servo positions, 1 um a count
    nYActual AT %I* : DINT;
    wXControl AT %Q* : WORD;         // bits 15 on, 14 enable, 13 run
    wYControl AT %Q* : WORD;
    nXSet AT %Q* : DINT;             // servo set points, 1 um a count
    nYSet AT %Q* : DINT;
    // the rig's constants; the twin writes the scenario's at start and checks them
    fKx : LREAL := 150.0;            // x coil, N/m
    fKy : LREAL := 90.0;             // y coil, N/m
    fPreX : LREAL := 0.0;            // extensions at home, m
    fPreY : LREAL := 0.01;
    fLimitX : LREAL := 300000.0;     // set point limits, counts
    fLimitY : LREAL := 300000.0;
    fTravelX : LREAL := 0.3;         // trip: the raft beyond this on x, m
    fTravelY : LREAL := 0.25;        // trip: the raft beyond this on y, m
    fCount_m : LREAL := 0.000001;
    fCube : LREAL;
    fbX : FB_CoilServo;
    fbY : FB_CoilServo;
END_VAR

GVL_Gantry.fRaftX_m := DINT_TO_LREAL(nBridgeCounts) * 0.00001;
GVL_Gantry.fRaftY_m := -DINT_TO_LREAL(nRaftCounts) * 0.000005;
GVL_Gantry.fSendX_m := GVL_Gantry.fRaftX_m * GVL_Gantry.fLenScale;
GVL_Gantry.fSendY_m := GVL_Gantry.fRaftY_m * GVL_Gantry.fLenScale;
fCube := GVL_Gantry.fForceScale * GVL_Gantry.fForceScale * GVL_Gantry.fForceScale;
IF GVL_Gantry.bCoupled AND NOT GVL_Gantry.bTripped THEN
    GVL_Gantry.fWantX_N := GVL_Gantry.fFemX_N / fCube;
    GVL_Gantry.fWantY_N := GVL_Gantry.fFemY_N / fCube;
ELSE
    GVL_Gantry.fWantX_N := 0.0;
    GVL_Gantry.fWantY_N := 0.0;
END_IF
fbX(fRaft_m := GVL_Gantry.fRaftX_m, fForce_N := GVL_Gantry.fWantX_N, fSide := -1.0, fK := fKx,
    fPre := fPreX, fLimitCounts := fLimitX, fCount_m := fCount_m);
fbY(fRaft_m := GVL_Gantry.fRaftY_m, fForce_N := GVL_Gantry.fWantY_N, fSide := 1.0, fK := fKy,
    fPre := fPreY, fLimitCounts := fLimitY, fCount_m := fCount_m);
nXSet := fbX.nSetCounts;
nYSet := fbY.nSetCounts;

IF NOT GVL_Gantry.bTripped THEN
    IF ABS(GVL_Gantry.fRaftX_m) > fTravelX THEN
        GVL_Gantry.bTripped := TRUE;
        GVL_Gantry.nTripCode := 1;
    ELSIF ABS(GVL_Gantry.fRaftY_m) > fTravelY THEN
        GVL_Gantry.bTripped := TRUE;
        GVL_Gantry.nTripCode := 5;
    ELSIF fbX.bBeyondLimit THEN
        GVL_Gantry.bTripped := TRUE;
        GVL_Gantry.nTripCode := 2;
    ELSIF fbY.bBeyondLimit THEN
        GVL_Gantry.bTripped := TRUE;
        GVL_Gantry.nTripCode := 3;
    ELSIF GVL_Gantry.bFemFault THEN
        GVL_Gantry.bTripped := TRUE;
        GVL_Gantry.nTripCode := 4;
    END_IF
END_IF
IF GVL_Gantry.bServosOn AND NOT GVL_Gantry.bTripped THEN
    wXControl := 16#E000;
    wYControl := 16#E000;
ELSE
    wXControl := 0;
    wYControl := 0;
END_IF
END_PROGRAM
