// Sine test of the mooring drive (called in C.1, not listed in the thesis): a set point sine
// added to the left drive's position when RTHMT is not running (thesis 6.1.1, 8.0.1).
PROGRAM TestRunSine
VAR
    bRun : BOOL := FALSE;
    fAmp : LREAL := 500000; // counts: 5 cm
    fPeriod : LREAL := 2; // s, the 2 s sine of thesis 8.0.1
    diTime : DINT;
    runEdge : R_TRIG;
END_VAR
VAR_OUTPUT
    // Added: an output, as DriveCommandsLeft reads it (a read of another program's VAR is
    // TwinCAT's static-analysis warning SA0102)
    fSinePos : LREAL;
END_VAR
runEdge(CLK := bRun);
IF runEdge.Q THEN
    diTime := 0;
END_IF
IF bRun THEN
    diTime := diTime + 1;
    fSinePos := fAmp * SIN(2.0 * 3.14159265358979 * 0.001 * DINT_TO_LREAL(diTime) / fPeriod);
ELSE
    fSinePos := 0;
END_IF
END_PROGRAM
