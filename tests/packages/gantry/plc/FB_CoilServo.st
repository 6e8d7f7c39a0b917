// One coil spring between the raft and one position servo on one side of it. The coil's
// tension is fK * (fSide * (servo - raft) + fPre) and it pulls the raft towards fSide, so
// the servo's set point for a force fForce_N along +axis is raft + fForce_N / fK - fSide * fPre.
FUNCTION_BLOCK FB_CoilServo
VAR_INPUT
    fRaft_m : LREAL;                 // the raft along the axis, model scale
    fForce_N : LREAL;                // the force wanted on the raft along +axis
    fSide : LREAL;                   // -1: the servo sits on the -axis side, +1: on +axis
    fK : LREAL;                      // the coil's stiffness, N/m
    fPre : LREAL;                    // the coil's extension at home, m
    fLimitCounts : LREAL;            // the set point's software limit, counts
    fCount_m : LREAL;                // one set point count, m
END_VAR
VAR_OUTPUT
    nSetCounts : DINT;
    bBeyondLimit : BOOL;
END_VAR
VAR
    fSet_m : LREAL;
    fCounts : LREAL;
END_VAR
fSet_m := fRaft_m + fForce_N / fK - fSide * fPre;
fCounts := fSet_m / fCount_m;
bBeyondLimit := ABS(fCounts) > fLimitCounts;
IF NOT bBeyondLimit THEN
    nSetCounts := LREAL_TO_DINT(fCounts);
END_IF
END_FUNCTION_BLOCK
