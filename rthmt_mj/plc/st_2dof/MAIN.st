// Main program of the 2-DOF rig: encoders, link scaling, start ramp, the environmental
// sines, both axes, the link watchdog, the control words (see ../st/MAIN.st for the 1-DOF).
PROGRAM MAIN
VAR
    // the numerical side's symbols, full scale: surge and sway out, forces and time in
    SurgeFromPLC, SwayFromPLC : LREAL;
    ForceXFromFEM, ForceYFromFEM, FEMTime : LREAL;
    scaleForce : LREAL := 34; // as ../st/MAIN.st
    bLinkFault : BOOL := FALSE;
    bRunEnded : BOOL := FALSE;
    PlcTime : LREAL;
    WatchdogCycles : INT := 50;
    wdCount : INT;
    lastFEMTime : LREAL;
    Surge, Sway, ForceX, ForceY : LREAL; // model scale
    bCalibrate : BOOL := FALSE;
    // start ramp of the mooring drives (thesis 6.3, C.5), restarted by runRTHMT
    rampstep : UDINT := 2000;
    teller : UDINT;
    rampfactor : LREAL;
    runEdge : R_TRIG;
    // environmental sines (C.7), one amplitude per axis: the wave heading splits them
    TurnOnWaves : BOOL := FALSE;
    fAmpSurge : LREAL := 3000000; // counts
    fAmpSway : LREAL := 0;
    fPeriod : LREAL := 5; // s
    diTime : DINT;
    wavesEdge : R_TRIG;
    fWave : LREAL;
    fbSurgeEnc, fbSwayEnc : FB_Encoder;
    fbSurge, fbSway : FB_Axis;
    cw1, cw2, cw3, cw4 : FB_ControlWord;
END_VAR

PlcTime := PlcTime + 0.001;
fbSurgeEnc(Counts := SurgeCounts);
fbSwayEnc(Counts := SwayCounts);
Surge := fbSurgeEnc.Pos;
Sway := fbSwayEnc.Pos;
SurgeFromPLC := Surge * scaleDisp;
SwayFromPLC := Sway * scaleDisp;
ForceX := ForceXFromFEM / EXPT(scaleForce, 3);
ForceY := ForceYFromFEM / EXPT(scaleForce, 3);

runEdge(CLK := runRTHMT);
IF runEdge.Q THEN
    teller := 0;
END_IF
IF teller < rampstep THEN
    teller := teller + 1;
END_IF
rampfactor := UDINT_TO_LREAL(teller) / UDINT_TO_LREAL(rampstep);

wavesEdge(CLK := TurnOnWaves);
IF wavesEdge.Q THEN
    diTime := 0;
END_IF
IF TurnOnWaves THEN
    diTime := diTime + 1;
    fWave := SIN(6.28 * 0.001 * DINT_TO_LREAL(diTime) / fPeriod);
ELSE
    fWave := 0;
END_IF

fbSurge(Pos := Surge, PosMooring := diPos1, PosEnv := diPos2, RingMooring := Ring1,
        RingEnv := Ring2, StatusMooring := wStatus1, StatusEnv := wStatus2,
        ForceTarget := ForceX, EnvSetPoint := fAmpSurge * fWave, Ramp := rampfactor,
        bCalibrate := bCalibrate, CauseBase := 0);
fbSway(Pos := Sway, PosMooring := diPos3, PosEnv := diPos4, RingMooring := Ring3,
       RingEnv := Ring4, StatusMooring := wStatus3, StatusEnv := wStatus4,
       ForceTarget := ForceY, EnvSetPoint := fAmpSway * fWave, Ramp := rampfactor,
       bCalibrate := bCalibrate, CauseBase := 10);
bCalibrate := FALSE;
diTarget1 := fbSurge.TargetMooring;
diTarget2 := fbSurge.TargetEnv;
diTarget3 := fbSway.TargetMooring;
diTarget4 := fbSway.TargetEnv;

IF bLinkFault AND startRTHMT AND NOT bTrip THEN
    bTrip := TRUE;
    TripCause := 6;
END_IF
IF FEMTime <> lastFEMTime THEN
    wdCount := 0;
    lastFEMTime := FEMTime;
ELSIF runRTHMT AND WatchdogCycles > 0 THEN
    wdCount := wdCount + 1;
    IF wdCount >= WatchdogCycles AND NOT bTrip THEN
        bTrip := TRUE;
        TripCause := 7;
    END_IF
END_IF

cw1(bOn := bDrivesOn);
cw2(bOn := bDrivesOn);
cw3(bOn := bDrivesOn);
cw4(bOn := bDrivesOn);
wCtrlWord1 := cw1.wCtrl;
wCtrlWord2 := cw2.wCtrl;
wCtrlWord3 := cw3.wCtrl;
wCtrlWord4 := cw4.wCtrl;
END_PROGRAM
