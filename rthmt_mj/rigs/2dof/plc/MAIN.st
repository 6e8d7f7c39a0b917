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
    ForceX, ForceY : LREAL; // model scale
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
    // waves turned off ramp the sines down over RampDownCycles from where they stood, not in
    // one cycle (appendix E; as ../st/EnvironmentalForcing.st)
    RampDownCycles : DINT := 2000;
    wavesOffEdge : F_TRIG;
    fWaveOff : LREAL;
    diDown : DINT;
    fbSurgeEnc, fbSwayEnc : FB_Encoder;
    fbSurge, fbSway : FB_Axis;
    cw1, cw2, cw3, cw4 : FB_ControlWord;
END_VAR
VAR_OUTPUT
    // what the concepts' programs (after MAIN in the task) read of MAIN, as outputs (a read of
    // another program's VAR is TwinCAT's static-analysis warning SA0102)
    Surge, Sway : LREAL; // m, model scale
    SurgeMooringPull, SwayMooringPull : LREAL; // N, each axis' FB_Axis.MooringPull
END_VAR

PlcTime := PlcTime + 0.001;
fbSurgeEnc(Counts := GVL.SurgeCounts);
fbSwayEnc(Counts := GVL.SwayCounts);
Surge := fbSurgeEnc.Pos;
Sway := fbSwayEnc.Pos;
SurgeFromPLC := Surge * GVL.scaleDisp;
SwayFromPLC := Sway * GVL.scaleDisp;
ForceX := ForceXFromFEM / EXPT(scaleForce, 3);
ForceY := ForceYFromFEM / EXPT(scaleForce, 3);

runEdge(CLK := GVL.runRTHMT);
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
wavesOffEdge(CLK := TurnOnWaves);
IF wavesOffEdge.Q THEN
    fWaveOff := fWave;
    diDown := 0;
END_IF
IF TurnOnWaves THEN
    diTime := diTime + 1;
    fWave := SIN(6.28 * 0.001 * DINT_TO_LREAL(diTime) / fPeriod);
ELSIF diDown < RampDownCycles THEN
    diDown := diDown + 1;
    fWave := fWaveOff * (1.0 - DINT_TO_LREAL(diDown) / DINT_TO_LREAL(RampDownCycles));
ELSE
    fWave := 0;
END_IF

fbSurge(Pos := Surge, PosMooring := GVL.diPos1, PosEnv := GVL.diPos2, RingMooring := GVL.Ring1,
        RingEnv := GVL.Ring2, StatusMooring := GVL.wStatus1, StatusEnv := GVL.wStatus2,
        ForceTarget := ForceX, EnvSetPoint := fAmpSurge * fWave, Ramp := rampfactor,
        bCalibrate := bCalibrate, CauseBase := 0);
fbSway(Pos := Sway, PosMooring := GVL.diPos3, PosEnv := GVL.diPos4, RingMooring := GVL.Ring3,
       RingEnv := GVL.Ring4, StatusMooring := GVL.wStatus3, StatusEnv := GVL.wStatus4,
       ForceTarget := ForceY, EnvSetPoint := fAmpSway * fWave, Ramp := rampfactor,
       bCalibrate := bCalibrate, CauseBase := 10);
bCalibrate := FALSE;
GVL.diTarget1 := fbSurge.TargetMooring;
GVL.diTarget2 := fbSurge.TargetEnv;
GVL.diTarget3 := fbSway.TargetMooring;
GVL.diTarget4 := fbSway.TargetEnv;
SurgeMooringPull := fbSurge.MooringPull;
SwayMooringPull := fbSway.MooringPull;

IF bLinkFault AND GVL.startRTHMT AND NOT GVL.bTrip THEN
    GVL.bTrip := TRUE;
    GVL.TripCause := 6;
END_IF
IF FEMTime <> lastFEMTime THEN
    wdCount := 0;
    lastFEMTime := FEMTime;
ELSIF GVL.runRTHMT AND WatchdogCycles > 0 THEN
    wdCount := wdCount + 1;
    IF wdCount >= WatchdogCycles AND NOT GVL.bTrip THEN
        GVL.bTrip := TRUE;
        GVL.TripCause := 7;
    END_IF
END_IF

cw1(bOn := GVL.bDrivesOn);
cw2(bOn := GVL.bDrivesOn);
cw3(bOn := GVL.bDrivesOn);
cw4(bOn := GVL.bDrivesOn);
GVL.wCtrlWord1 := cw1.wCtrl;
GVL.wCtrlWord2 := cw2.wCtrl;
GVL.wCtrlWord3 := cw3.wCtrl;
GVL.wCtrlWord4 := cw4.wCtrl;
END_PROGRAM
