// Cable-driven mooring actuator (issue 18; SINTEF Ocean's ReaTHM winches): an opposing pair of
// lines, each from a winch in velocity mode, each with a load cell (FB_CablePair). Called by
// the task after MAIN. The net pull towards -x that the mooring asks (as MooringForce) is
// shared by the pair so that both lines stay taut.
PROGRAM MooringCable
VAR
    fCellLeft AT %I* : REAL; // N, left line's tension
    fCellRight AT %I* : REAL; // N, right line's tension
    diRateLeft AT %Q* : DINT; // drum rate set points, 1e-6 rad/s per bit (pay-out positive)
    diRateRight AT %Q* : DINT;
    // the twin writes these from actuation.* at start-up (rthmt_mj/loop/plc_constants.py)
    bForceLoop : BOOL := TRUE;
    bVelocityFF : BOOL := TRUE;
    fPretension : LREAL := 30.0; // N
    fMinTension : LREAL := 5.0; // N
    fCableStiffness : LREAL := 2000.0; // N/m
    fAdmittance : LREAL := 0.05; // m/s per N
    fDrumRadius : LREAL := 0.025; // m
    fRateMax : LREAL := 2.0; // m/s of line
    fbPair : FB_CablePair;
END_VAR

fbPair(bEnable := DriveCommandsLeft.bFollowing1 AND NOT GVL.bTrip,
       bForceLoop := bForceLoop, bVelocityFF := bVelocityFF,
       fNet := SurgeForce.Fx2Base - GVL.rampfactor * SurgeForce.ForceTarget,
       fCellLeft := REAL_TO_LREAL(fCellLeft), fCellRight := REAL_TO_LREAL(fCellRight),
       fPos := GVL.Surgepos, fPretension := fPretension, fMinTension := fMinTension,
       fCableStiffness := fCableStiffness, fAdmittance := fAdmittance,
       fDrumRadius := fDrumRadius, fRateMax := fRateMax);
diRateLeft := fbPair.diRateLeft;
diRateRight := fbPair.diRateRight;
GVL.motorpos1 := 0.5 * DINT_TO_LREAL(GVL.PosDrive1);
END_PROGRAM
