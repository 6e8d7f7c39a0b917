// One opposing pair of cable-driven actuators on one axis (issue 18; SINTEF Ocean's ReaTHM
// winches): two lines, each from a winch in velocity mode, each with a load cell. The net
// pull towards -axis that the mooring asks (fNet) is shared so that both lines stay taut:
// left (-axis side) = pretension + net/2, right = pretension - net/2, neither below
// fMinTension. Each line's FB_ForceLoop gives its winch's pay-out rate (admittance: pay out
// while the line is tighter than asked), fed forward with the floater's velocity and the
// set point's own rate over the line's stiffness; the drum's rate goes to the winch.
// MooringCable (the thesis' 1-DOF PLC) runs one, MooringCable2D (the 2-DOF rig's) one per axis.
FUNCTION_BLOCK FB_CablePair
VAR_INPUT
    bEnable : BOOL;
    bForceLoop : BOOL := TRUE;
    bVelocityFF : BOOL := TRUE;
    fNet : LREAL; // N, the pull towards -axis asked of the pair
    fCellLeft : LREAL; // N, the -axis line's tension
    fCellRight : LREAL; // N, the +axis line's tension
    fPos : LREAL; // m, the floater along the axis (the encoder's)
    fPretension : LREAL; // N
    fMinTension : LREAL; // N
    fCableStiffness : LREAL; // N/m
    fAdmittance : LREAL; // m/s per N
    fDrumRadius : LREAL; // m
    fRateMax : LREAL; // m/s of line
END_VAR
VAR_OUTPUT
    diRateLeft : DINT; // drum rate set points, 1e-6 rad/s per bit (pay-out positive)
    diRateRight : DINT;
END_VAR
VAR
    fbLeft, fbRight : FB_ForceLoop;
    fSetLeft, fSetRight, fPrevLeft, fPrevRight, fVel, fPrevPos : LREAL;
    fFFLeft, fFFRight : LREAL;
    bWasEnabled : BOOL;
END_VAR

fSetLeft := fPretension + 0.5 * fNet;
fSetRight := fPretension - 0.5 * fNet;
IF fSetRight < fMinTension THEN
    fSetRight := fMinTension;
    fSetLeft := fMinTension + fNet;
ELSIF fSetLeft < fMinTension THEN
    fSetLeft := fMinTension;
    fSetRight := fMinTension - fNet;
END_IF
IF NOT bWasEnabled THEN // no set point rate at the first cycle
    fPrevLeft := fSetLeft;
    fPrevRight := fSetRight;
    fPrevPos := fPos;
END_IF
bWasEnabled := bEnable;
// the floater's velocity from the encoder, lightly low-passed (2 cycles)
fVel := 0.5 * fVel + 0.5 * (fPos - fPrevPos) / 0.001;
fPrevPos := fPos;
IF NOT bVelocityFF THEN
    fVel := 0.0;
END_IF
// the left line lengthens as the floater moves towards +axis, the right one shortens
fFFLeft := fVel - (fSetLeft - fPrevLeft) / 0.001 / fCableStiffness;
fFFRight := -fVel - (fSetRight - fPrevRight) / 0.001 / fCableStiffness;
fPrevLeft := fSetLeft;
fPrevRight := fSetRight;
// error = measured - asked: a line tighter than asked pays out
fbLeft(bEnable := bEnable, bClosed := bForceLoop, fSetpoint := fCellLeft,
       fActual := fSetLeft, fFeedForward := fFFLeft, fKff := 0.0, fKp := fAdmittance,
       fKi := 0.0, fCycle_s := 0.001, fOutMin := -fRateMax, fOutMax := fRateMax);
fbRight(bEnable := bEnable, bClosed := bForceLoop, fSetpoint := fCellRight,
        fActual := fSetRight, fFeedForward := fFFRight, fKff := 0.0, fKp := fAdmittance,
        fKi := 0.0, fCycle_s := 0.001, fOutMin := -fRateMax, fOutMax := fRateMax);
diRateLeft := LREAL_TO_DINT(fbLeft.fOut / fDrumRadius * 1.0E6);
diRateRight := LREAL_TO_DINT(fbRight.fOut / fDrumRadius * 1.0E6);
END_FUNCTION_BLOCK
