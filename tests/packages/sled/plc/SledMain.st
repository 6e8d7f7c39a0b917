// The sled rig's one task: read the sled's encoder, send its surge, make the FEM's force with
// the coil spring by placing the servo (the spring's extension is the force over its stiffness).
PROGRAM SledMain
VAR
    nSledCounts AT %I* : DINT;       // sled encoder: 10 um a count, counting up along +x
    wServoStatus AT %I* : WORD;      // bit 3: the servo follows its set point
    nServoActual AT %I* : DINT;      // servo position, 1 um a count
    wServoCtrl AT %Q* : WORD;        // bits 15 on, 14 enable, 13 run
    nServoSet AT %Q* : DINT;         // servo set point, 1 um a count
    fCoilK : LREAL := 120.0;         // the coil's stiffness, N/m
    fCoilPre : LREAL := 0.0;         // its extension at home, m
    fSurgeMax : LREAL := 0.3;        // trip beyond this, m
    fServoSet_m : LREAL;
    fScale3 : LREAL;
END_VAR

GVL_Sled.fSurge_m := DINT_TO_LREAL(nSledCounts) * 0.00001;
GVL_Sled.fToFem_m := GVL_Sled.fSurge_m * GVL_Sled.fLengthScale;
fScale3 := GVL_Sled.fForceScale * GVL_Sled.fForceScale * GVL_Sled.fForceScale;
IF GVL_Sled.bCouple AND NOT GVL_Sled.bTrip THEN
    GVL_Sled.fCmd_N := GVL_Sled.fFromFem_N / fScale3;
ELSE
    GVL_Sled.fCmd_N := 0.0;
END_IF
// the coil pulls the sled towards +x with fCoilK * (fCoilPre + servo - sled)
fServoSet_m := GVL_Sled.fSurge_m - fCoilPre + GVL_Sled.fCmd_N / fCoilK;
nServoSet := LREAL_TO_DINT(fServoSet_m * 1000000.0);
IF ABS(GVL_Sled.fSurge_m) > fSurgeMax AND NOT GVL_Sled.bTrip THEN
    GVL_Sled.bTrip := TRUE;
    GVL_Sled.nTripCode := 1;
END_IF
IF GVL_Sled.bFemFault AND NOT GVL_Sled.bTrip THEN
    GVL_Sled.bTrip := TRUE;
    GVL_Sled.nTripCode := 2;
END_IF
IF GVL_Sled.bServoOn AND NOT GVL_Sled.bTrip THEN
    wServoCtrl := 16#E000;
ELSE
    wServoCtrl := 0;
END_IF
END_PROGRAM
