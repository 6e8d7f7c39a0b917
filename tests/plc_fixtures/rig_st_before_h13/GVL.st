// Global variables of the rig's PLC (thesis appendix C.8), completed.
VAR_GLOBAL
    motorpos2, Surgepos, rampfactor, scopeSurge, FromPlc, scopeForce,
    FromJava, SurgePosLM10, motorpos1 : LREAL;
    scaleDisp : LREAL := 30; //Input to Reflex should be fullscale
    PosDrive1 : DINT;
    // Added: the listing read only PosDrive1, yet SurgeForce needs the right drive too.
    PosDrive2 : DINT;
    // Added: the RTHMT switches, shared by both drive programs (the listing kept them local
    // to DriveCommandsLeft, so the right drive could not see them).
    startRHTMT : BOOL := FALSE;
    runRHTMT : BOOL := FALSE;
    // Added: safety trip shared by both drives; TripCause 1 = left set point beyond its
    // software limit, 2 = right set point, 3 = left drive position, 4 = right drive position,
    // 5 = carriage surge beyond +-SurgeLimit, 6 = link fault (MAIN.bLinkFault),
    // 7 = link watchdog (no new force for MAIN.WatchdogCycles)
    bTrip : BOOL := FALSE;
    TripCause : INT := 0;
    // Added: monitor of the drive correction, GL.scopeDx in appendix E
    scopeDx : LREAL;
END_VAR
