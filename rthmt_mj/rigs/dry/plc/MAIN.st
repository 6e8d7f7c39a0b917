// Main program (thesis appendix C.1), completed.
PROGRAM MAIN
VAR
    DoubleFromJava, HlATime, LRealFromPLC : LREAL;
    scaling : BOOL := TRUE;
    scaleForce : LREAL := 34; //34 during EMT and RHTMT
    // Added: a fault reported by the numerical side (the FEM or its link)
    bLinkFault : BOOL := FALSE;
    // Added: set when the test is over; the numerical side (rthmt bridge) then stops
    bRunEnded : BOOL := FALSE;
    // Added: the PLC's clock (s, model time), read with the surge so that the numerical
    // side knows when the surge was taken (its reads are paced, not exact)
    PlcTime : LREAL;
    // Added: delay compensation (issue 17, compensator a): polynomial extrapolation of the
    // surge sent to the FEM (FB_SurgePredictor), order DelayCompOrder from samples
    // DelayCompSpacing cycles apart, over the loop delay the PLC measures (bDelayCompMeasured)
    // or over DelayComp_s. DelayCompStampLead_s: see FB_SurgePredictor (the twin sets it from
    // the link's sub-step predictor)
    bDelayComp : BOOL := FALSE;
    DelayComp_s : LREAL := 0.004;
    DelayCompOrder : INT := 2;
    DelayCompSpacing : INT := 8;
    bDelayCompMeasured : BOOL := TRUE;
    DelayCompStampLead_s : LREAL := 0.004;
    fbSurgePred : FB_SurgePredictor;
    SurgeSent : LREAL;
    // Added (issue 17): online stability guard (FB_StabilityGuard), TripCause 10; the twin
    // writes its thresholds
    bStabilityGuard : BOOL := FALSE;
    fbGuard : FB_StabilityGuard;
    bStabilityWarn : BOOL;
    // Added: link watchdog: the numerical side writes HlATime with every new force; if it
    // stops changing for WatchdogCycles while RTHMT runs, the rig trips (0: off)
    WatchdogCycles : INT := 50;
    wdCount : INT;
    lastHlATime : LREAL;
END_VAR

PlcTime := PlcTime + 0.001; // the 1 ms task

// Added: delay compensation (see bDelayComp); HlATime is full scale when scaling
IF scaling THEN
    fbSurgePred.fStamp_s := HlATime / SQRT(GVL.scaleDisp);
ELSE
    fbSurgePred.fStamp_s := HlATime;
END_IF
fbSurgePred(fIn_m := GVL.FromPlc, bEnable := bDelayComp, nOrder := DelayCompOrder,
            nSpacing := DelayCompSpacing, bMeasured := bDelayCompMeasured,
            fHorizonFixed_s := DelayComp_s, fPlcTime_s := PlcTime,
            fStampLead_s := DelayCompStampLead_s);
SurgeSent := fbSurgePred.fOut_m;

//Scaling of parameters in Reflex
IF scaling = TRUE THEN
    LRealFromPLC := SurgeSent * GVL.scaleDisp; // listing: FromPlc * scaleDisp
    GVL.FromJava := DoubleFromJava / (EXPT(scaleForce, 3));
    GVL.scopeForce := GVL.FromJava;
    GVL.scopeSurge := LRealFromPLC;
ELSE
    LRealFromPLC := SurgeSent; // listing: FromPlc
    GVL.FromJava := DoubleFromJava;
    GVL.scopeForce := -GVL.FromJava;
    GVL.scopeSurge := LRealFromPLC;
END_IF

// Added: a link fault trips the rig like a limit breach.
IF bLinkFault AND GVL.startRHTMT AND NOT GVL.bTrip THEN
    GVL.bTrip := TRUE;
    GVL.TripCause := 6;
END_IF
IF HlATime <> lastHlATime THEN
    wdCount := 0;
    lastHlATime := HlATime;
ELSIF GVL.runRHTMT AND WatchdogCycles > 0 THEN
    wdCount := wdCount + 1;
    IF wdCount >= WatchdogCycles AND NOT GVL.bTrip THEN
        GVL.bTrip := TRUE;
        GVL.TripCause := 7;
    END_IF
END_IF

DriveCommandsLeft();
ReadTracking(); // Added: optical tracking, before ReadSurgePos reads it
ReadSurgePos();
SurgeForce();
// Added (issue 17): the stability guard, after SurgeForce and before DriveCommandsRight, so
// that its trip switches both drives off in this cycle; armed from runRHTMT (a runaway of
// a light carriage can start inside the start ramp)
fbGuard(bEnable := bStabilityGuard, bArm := GVL.runRHTMT,
        fAchieved_N := SurgeForce.SumKraft
            - SurgeForce.springstiff2 * (SurgeForce.PosDrive2_m - SurgeForce.EnvDrivePos0),
        fSurge_m := GVL.Surgepos, fFemForce_N := GVL.FromJava,
        fAge_s := fbSurgePred.fAge_s, fExtra_N := SurgeForce.FricFF);
bStabilityWarn := fbGuard.bWarn;
IF fbGuard.bTripped AND NOT GVL.bTrip THEN
    GVL.bTrip := TRUE;
    GVL.TripCause := 10;
END_IF
EnvironmentalForcing(); // listing: Enviromentalforcing

TestRunSine();
DriveCommandsRight();
END_PROGRAM
