// Added (thesis ch. 10: 'Use QTM position sensor for the model instead of incremental
// encoder'): the floater's 6-DOF pose from Qualisys Track Manager in the process image (QTM
// delivers over EtherCAT, thesis 3.5 and ch. 10), in mm and degrees as QTM streams it. Its
// surge, filtered by FB_PoseFilter, goes to GVL.SurgePosQTM; ReadSurgePos sends it on instead
// of the carriage encoder's when GVL.bUseQTM. A dropout longer than the filter's nTripCycles
// during RTHMT trips the rig (TripCause 9). The twin writes the settings from the scenario's
// [tracking] section at start-up, as the operator sets them in TwinCAT.
PROGRAM ReadTracking
VAR
    nFrame AT %I* : UDINT;
    fX_mm AT %I* : REAL;
    fY_mm AT %I* : REAL;
    fZ_mm AT %I* : REAL;
    fRoll_deg AT %I* : REAL;
    fPitch_deg AT %I* : REAL;
    fYaw_deg AT %I* : REAL;
    fResidual_mm AT %I* : REAL;
    fbSurge : FB_PoseFilter;
    bFilter : BOOL := TRUE;
    fCutoff_Hz : LREAL := 5.0;
    fMaxResidual_mm : LREAL := 2.0;
    fGate_m : LREAL := 0.01;
    fMaxSpeed_m_per_s : LREAL := 1.0;
    nHoldCycles : UDINT := 60; // 1.5 frames at 25 Hz
    nTripCycles : UDINT := 500;
END_VAR

fbSurge(nFrame := nFrame, fRaw_m := REAL_TO_LREAL(fX_mm) * 0.001,
        fResidual_mm := REAL_TO_LREAL(fResidual_mm), bEnable := bFilter, fCycle_s := 0.001,
        fCutoff_Hz := fCutoff_Hz, fMaxResidual_mm := fMaxResidual_mm, fGate_m := fGate_m,
        fMaxSpeed_m_per_s := fMaxSpeed_m_per_s, nHoldCycles := nHoldCycles,
        nTripCycles := nTripCycles);
GVL.SurgePosQTM := fbSurge.fPos_m;
GVL.bQTMHold := fbSurge.bHold;
IF GVL.bUseQTM AND GVL.runRHTMT AND fbSurge.bLostTooLong AND NOT GVL.bTrip THEN
    GVL.bTrip := TRUE;
    GVL.TripCause := 9;
END_IF
END_PROGRAM
