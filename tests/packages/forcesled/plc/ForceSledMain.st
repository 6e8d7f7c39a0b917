// The force sled's one task: read the sled's encoder, send its surge, and make the FEM's force
// on the sled with the forcer: the load link pulls the sled towards -x (the forcer's side) with
// its tension, so the tension set point is minus the force along +x. A PI loop on the load cell
// (the forcer's own current loop is fast; the integral takes out its rail friction).
PROGRAM ForceSledMain
VAR
    nSledCounts AT %I* : DINT;       // sled encoder: 20 um a count, counting up along +x
    wForcerStatus AT %I* : WORD;     // bit 3: the forcer follows its set point
    nForcerActual AT %I* : DINT;     // forcer position (not used by the loop)
    fCell_N AT %I* : REAL;           // load cell: the link's tension, N
    wForcerCtrl AT %Q* : WORD;       // bits 15 on, 14 enable, 13 run
    nForcerSet AT %Q* : DINT;        // forcer force set point along +x of its rail, fForceBit N a count
    fKi : LREAL := 20.0;             // force loop integral gain, 1/s
    fForceBit : LREAL := 0.001;      // N a count of the set point
    fForceMax : LREAL := 200.0;      // N, the set point's clamp
    fSurgeMax : LREAL := 0.25;       // trip beyond this, m
    fScale3 : LREAL;
    fTensionSet_N : LREAL;
    fIntegral_N : LREAL;
    fOut_N : LREAL;
    bFollowing : BOOL;
END_VAR

GVL_FSled.fClock_s := GVL_FSled.fClock_s + 0.001;
GVL_FSled.fSurge_m := DINT_TO_LREAL(nSledCounts) * 0.00002;
GVL_FSled.fToFem_m := GVL_FSled.fSurge_m * GVL_FSled.fLengthScale;
fScale3 := GVL_FSled.fForceScale * GVL_FSled.fForceScale * GVL_FSled.fForceScale;
IF GVL_FSled.bCouple AND NOT GVL_FSled.bTrip THEN
    GVL_FSled.fCmd_N := GVL_FSled.fFromFem_N / fScale3;
ELSE
    GVL_FSled.fCmd_N := 0.0;
END_IF
// the link pulls the sled towards -x: a force F along +x is a tension of -F
fTensionSet_N := -GVL_FSled.fCmd_N;
bFollowing := (wForcerStatus AND 16#0008) <> 0;
IF bFollowing AND NOT GVL_FSled.bTrip THEN
    fIntegral_N := fIntegral_N + fKi * (fTensionSet_N - REAL_TO_LREAL(fCell_N)) * 0.001;
    fIntegral_N := LIMIT(-fForceMax, fIntegral_N, fForceMax);
ELSE
    fIntegral_N := 0.0;
END_IF
// the forcer pulls its wagon towards -x (away from the sled) to tension the link
fOut_N := LIMIT(-fForceMax, fTensionSet_N + fIntegral_N, fForceMax);
nForcerSet := LREAL_TO_DINT(-fOut_N / fForceBit);
IF ABS(GVL_FSled.fSurge_m) > fSurgeMax AND NOT GVL_FSled.bTrip THEN
    GVL_FSled.bTrip := TRUE;
    GVL_FSled.nTripCode := 1;
END_IF
IF GVL_FSled.bFemFault AND NOT GVL_FSled.bTrip THEN
    GVL_FSled.bTrip := TRUE;
    GVL_FSled.nTripCode := 2;
END_IF
IF GVL_FSled.bForcerOn AND NOT GVL_FSled.bTrip THEN
    wForcerCtrl := 16#E000;
ELSE
    wForcerCtrl := 0;
END_IF
END_PROGRAM
