// The gantry rig's globals: the link to the numerical side, per axis, and the operator's
// switches. qualified_only: every use names the list.
{attribute 'qualified_only'}
VAR_GLOBAL
    fLenScale : LREAL := 16.0;       // model to full scale, length
    fForceScale : LREAL := 16.0;     // model to full scale, force (divided by its cube)
    bServosOn : BOOL;                // operator: both servos powered and enabled
    bStartFem : BOOL;                // operator: the numerical side runs
    bCoupled : BOOL;                 // operator: the FEM's force is applied
    bTripped : BOOL;
    nTripCode : INT;
    fFemTime_s : LREAL;              // the FEM's time stamp of the newest force
    bFemFault : BOOL;
    // per axis, x then y: the raft's measured position (model scale), the same sent to the
    // FEM (full scale), the FEM's force (full scale) and the force commanded (model scale)
    fRaftX_m : LREAL;
    fRaftY_m : LREAL;
    fSendX_m : LREAL;
    fSendY_m : LREAL;
    fFemX_N : LREAL;
    fFemY_N : LREAL;
    fWantX_N : LREAL;
    fWantY_N : LREAL;
END_VAR
