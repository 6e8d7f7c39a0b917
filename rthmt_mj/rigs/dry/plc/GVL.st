// Global variables of the rig's PLC (thesis appendix C.8), completed.
// Added: qualified_only (TwinCAT 3's default for a new GVL): every program writes GVL.x.
{attribute 'qualified_only'}
VAR_GLOBAL
    motorpos2, Surgepos, rampfactor, scopeSurge, FromPlc, scopeForce,
    FromJava, SurgePosLM10, motorpos1 : LREAL;
    scaleDisp : LREAL := 30; //Input to Reflex should be fullscale
    PosDrive1 : DINT;
    // Added: the listing read only PosDrive1, yet SurgeForce reads both drives (thesis 6.2:
    // 'the actual drive position from both drives').
    PosDrive2 : DINT;
    // Added: the RTHMT switches, shared by both drive programs (the listing kept them local
    // to DriveCommandsLeft, so the right drive could not see them).
    startRHTMT : BOOL := FALSE;
    runRHTMT : BOOL := FALSE;
    // Added: safety trip shared by both drives; TripCause 1 = left set point beyond its
    // software limit, 2 = right set point, 3 = left drive position, 4 = right drive position,
    // 5 = carriage surge beyond +-SurgeLimit, 6 = link fault (MAIN.bLinkFault),
    // 7 = link watchdog (no new force for MAIN.WatchdogCycles), 8 = NaN force or surge,
    // 9 = optical tracking lost for longer than ReadTracking.nTripCycles,
    // 10 = stability guard: the actuation fed energy into the floater (MAIN.fbGuard)
    bTrip : BOOL := FALSE;
    TripCause : INT := 0;
    // Added: the drives' control words (the listing declared them in DriveCommandsLeft and
    // DriveCommandsRight, C.2, C.4): global so that a trip found by either program switches
    // both drives off in the same cycle; TwinCAT refuses writes to another program's locals.
    wCtrlWord1 AT %Q* : UINT;
    wCtrlWord2 AT %Q* : UINT;
    // Added: the right drive's actual position (the listing's DriveCommandsRight local, C.4):
    // global because SurgeForce reads it before DriveCommandsRight runs (a read of another
    // program's local is TwinCAT's static-analysis warning SA0102)
    diPosActualValue2 AT %I* : DINT;
    // Added: monitor of the drive correction, GL.scopeDx in appendix E
    scopeDx : LREAL;
    // Added: the floater's surge from optical tracking (ReadTracking, thesis ch. 10), used
    // instead of the carriage encoder's when bUseQTM (in water); bQTMHold: it is holding
    SurgePosQTM : LREAL;
    bUseQTM : BOOL := FALSE;
    bQTMHold : BOOL;
    // Added: a second in-water surge, a package's own motion chain (rigs/hull ReadMotion: the
    // tracker fused with an IMU on the hull, issue 32), written by that program in a task
    // before MAIN; ReadSurgePos sends it on instead of SurgePosQTM when bUseFused. Without such
    // a program bUseFused stays FALSE and nothing changes.
    SurgePosFused : LREAL;
    bUseFused : BOOL := FALSE;
END_VAR
