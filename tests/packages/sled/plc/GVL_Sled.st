// The sled rig's globals: what the numerical side reads and writes, and the operator's switches.
VAR_GLOBAL
    fLengthScale : LREAL := 25.0;    // model to full scale, length
    fForceScale : LREAL := 25.0;     // model to full scale, force (divided by its cube)
    bServoOn : BOOL;                 // operator: servo powered and enabled
    bStart : BOOL;                   // operator: the numerical side runs
    bCouple : BOOL;                  // operator: the FEM's force is applied
    bTrip : BOOL;
    nTripCode : INT;
    fSurge_m : LREAL;                // the sled's measured position, model scale
    fToFem_m : LREAL;                // its position sent to the FEM, full scale
    fFromFem_N : LREAL;              // the FEM's force, full scale
    fFemClock_s : LREAL;             // the FEM's time stamp of that force
    bFemFault : BOOL;
    fCmd_N : LREAL;                  // the force the servo is asked to make, model scale
END_VAR
