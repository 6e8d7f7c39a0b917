// One force-controlled mooring drive (issue 18): the drive in torque mode, joined to the
// floater by a stiff load link with a load cell; FB_ForceLoop closes on the load cell and the
// force goes to the drive as a DINT of fForceBit N per bit. The 2-DOF rig's MooringForce2D
// runs one per axis, the 1-DOF rig's MooringForce one on appendix C's programs.
FUNCTION_BLOCK FB_MooringForce
VAR_INPUT
    bEnable : BOOL;
    bClosed : BOOL := TRUE; // FALSE: open loop (set point straight to the drive)
    fTensionSet : LREAL; // N, the link's tension asked (it pulls the floater towards -axis)
    fLoadCell : LREAL; // N, the link's tension measured
    fKp : LREAL;
    fKi : LREAL; // 1/s
    fForceMax : LREAL; // N
    fForceBit : LREAL; // N per bit
END_VAR
VAR_OUTPUT
    diForceCmd : DINT; // the drive's force set point
    fMotorForce : LREAL; // N, along +axis on the forcer
END_VAR
VAR
    fbLoop : FB_ForceLoop;
END_VAR

fbLoop(bEnable := bEnable, bClosed := bClosed, fSetpoint := fTensionSet, fActual := fLoadCell,
       fFeedForward := 0.0, fKff := 1.0, fKp := fKp, fKi := fKi, fCycle_s := 0.001,
       fOutMin := -fForceMax, fOutMax := fForceMax);
// a higher tension needs the forcer to pull away from the floater, towards -axis
fMotorForce := -fbLoop.fOut;
diForceCmd := LREAL_TO_DINT(fMotorForce / fForceBit);
END_FUNCTION_BLOCK
