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
    // Added: delay compensation, a second-order polynomial extrapolation of the surge sent
    // to the FEM over DelayComp_s, from samples 8 cycles apart
    bDelayComp : BOOL := FALSE;
    DelayComp_s : LREAL := 0.004; // s: the link's latency and hold (the twin sets it)
    hist : ARRAY[0..16] OF LREAL; // ring buffer of FromPlc, newest at hist[iNew]
    iNew : INT;
    vPred, aPred, SurgeSent : LREAL;
    // Added: link watchdog: the numerical side writes HlATime with every new force; if it
    // stops changing for WatchdogCycles while RTHMT runs, the rig trips (0: off)
    WatchdogCycles : INT := 50;
    wdCount : INT;
    lastHlATime : LREAL;
END_VAR

// Added: delay compensation (see bDelayComp)
iNew := (iNew + 1) MOD 17;
hist[iNew] := GVL.FromPlc;
IF bDelayComp THEN
    vPred := (hist[iNew] - hist[(iNew + 9) MOD 17]) / 0.008;
    aPred := (hist[iNew] - 2.0 * hist[(iNew + 9) MOD 17] + hist[(iNew + 1) MOD 17]) / (0.008 * 0.008);
    SurgeSent := GVL.FromPlc + vPred * DelayComp_s + 0.5 * aPred * DelayComp_s * DelayComp_s;
ELSE
    SurgeSent := GVL.FromPlc;
END_IF

PlcTime := PlcTime + 0.001; // the 1 ms task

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
EnvironmentalForcing(); // listing: Enviromentalforcing

TestRunSine();
DriveCommandsRight();
END_PROGRAM
