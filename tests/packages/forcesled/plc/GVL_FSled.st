// The force sled's globals: what the numerical side reads and writes, and the operator's switches.
VAR_GLOBAL
    fLengthScale : LREAL := 30.0;    // model to full scale, length
    fForceScale : LREAL := 30.0;     // model to full scale, force (divided by its cube)
    bForcerOn : BOOL;                // operator: forcer powered and enabled
    bStart : BOOL;                   // operator: the numerical side runs
    bCouple : BOOL;                  // operator: the FEM's force is applied
    bTrip : BOOL;
    nTripCode : INT;
    fSurge_m : LREAL;                // the sled's measured position, model scale
    fToFem_m : LREAL;                // its position sent to the FEM, full scale
    fFromFem_N : LREAL;              // the FEM's force along +x, full scale
    fFemClock_s : LREAL;             // the FEM's time stamp of that force
    bFemFault : BOOL;
    fClock_s : LREAL;                // the PLC's own clock, s (the ADS bridge steps the FEM to it)
    bRunEnded : BOOL;                // the test is over (the twin or the operator sets it)
    fCmd_N : LREAL;                  // the force on the sled along +x asked of the forcer, model scale
END_VAR
