// Main program (thesis appendix C.1), completed.
PROGRAM MAIN
VAR
    DoubleFromJava, HlATime, LRealFromPLC : LREAL;
    scaling : BOOL := TRUE;
    scaleForce : LREAL := 34; //34 during EMT and RHTMT
    // Added: a fault reported by the numerical side (the ADS bridge sets it, issue 7)
    bLinkFault : BOOL := FALSE;
END_VAR

//Scaling of parameters in Reflex
IF scaling = TRUE THEN
    LRealFromPLC := FromPlc * scaleDisp;
    FromJava := DoubleFromJava / (EXPT(scaleForce, 3));
    scopeForce := FromJava;
    scopeSurge := LRealFromPLC;
ELSE
    LRealFromPLC := FromPlc;
    FromJava := DoubleFromJava;
    scopeForce := -FromJava;
    scopeSurge := LRealFromPLC;
END_IF

// Added: a link fault trips the rig like a limit breach.
IF bLinkFault AND runRHTMT AND NOT bTrip THEN
    bTrip := TRUE;
    TripCause := 6;
END_IF

DriveCommandsLeft();
ReadSurgePos();
SurgeForce();
EnvironmentalForcing(); // listing: Enviromentalforcing

TestRunSine();
DriveCommandsRight();
END_PROGRAM
