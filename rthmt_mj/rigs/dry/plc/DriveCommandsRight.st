// Right drive: the environmental drive (thesis appendix C.4), completed and corrected.
PROGRAM DriveCommandsRight
VAR
    //Drive 1
    // listing: wCtrlWord2 AT %Q* : UINT; now GVL.wCtrlWord2 (a trip of either drive clears it)
    diPosControlValue2 AT %Q* : DINT;
    wStatusWord2 AT %I* : UINT;
    diVelActualValue2 AT %I* : DINT;
    diGotoPosition2, diCorrVelocity2 : DINT;
    // listing: diPosActualValue2 AT %I* : DINT; now GVL.diPosActualValue2 (SurgeForce, which
    // runs before this program, reads the same cycle's position)

    wCtrlValue2 : UINT;
    w2Bit13 : UINT := 2#0010_0000_0000_0000;
    w2Bit14 : UINT := 2#0100_0000_0000_0000;
    w2Bit15 : UINT := 2#1000_0000_0000_0000;
    bDrive2On2 : BOOL := FALSE; // Controlword bit 15
    bDrive2Enable2 : BOOL := FALSE; // Controlword bit 14
    bDrive2RstHalt2 : BOOL := FALSE; // Controlword bit 13

    //Emergency parameters
    // set points, 1e-7 m per bit (C.4); the twin writes them from drive.software_limit_right_m
    MaxlimitRightDrive : LREAL := 3500000;
    MinlimitRightDrive : LREAL := - 3500000;
END_VAR

//Drive1 commands left drive
// Added: the listing never read the right drive's position (SurgeForce needs it, thesis 6.2)
GVL.PosDrive2 := GVL.diPosActualValue2;

wCtrlValue2 := 0;
IF bDrive2RstHalt2 THEN
    wCtrlValue2 := w2Bit13;
END_IF
IF bDrive2Enable2 THEN
    wCtrlValue2 := wCtrlValue2 OR w2Bit14;
END_IF
IF bDrive2On2 THEN
    wCtrlValue2 := wCtrlValue2 OR w2Bit15;
END_IF
GVL.wCtrlWord2 := wCtrlValue2;

IF wStatusWord2.3 THEN //Bit 3 : Drive is following target pos
    diGotoPosition2 := LREAL_TO_DINT(GVL.motorpos2); // listing: REAL_TO_DINT of an LREAL
    diPosControlValue2 := diGotoPosition2;
// Send Target position command
END_IF
// listing: SHR(diVelActualValue2, 12); SHR of a DINT is TwinCAT's SA0052 (see the left drive)
diCorrVelocity2 := DWORD_TO_DINT(SHR(DINT_TO_DWORD(diVelActualValue2), 12));
// Modify velocity to 20 bits

//Emergency check Turn off position controll
IF GVL.motorpos2 > MaxlimitRightDrive OR GVL.motorpos2 < MinlimitRightDrive THEN
    // listing: turned off this drive only; a breach now trips both (GVL.bTrip)
    IF NOT GVL.bTrip THEN
        GVL.TripCause := 2;
    END_IF
    GVL.bTrip := TRUE;
END_IF
// Added (cause 4): the listing checked only the right set point. As for the left drive
// (cause 3), the actual position is watched too: a drive that does not reach its set point
// (pushed by the spring after a fault, a collision) is caught where it is. From startRHTMT on
// only, as the left drive's checks, since before it the operator jogs the drives to their
// pretension positions (thesis 6.2). 20 000 bit per mm (C.6 line 16), limits in 1e-7 m per bit.
IF GVL.startRHTMT AND (0.5 * DINT_TO_LREAL(GVL.PosDrive2) > MaxlimitRightDrive
        OR 0.5 * DINT_TO_LREAL(GVL.PosDrive2) < MinlimitRightDrive) THEN
    IF NOT GVL.bTrip THEN
        GVL.TripCause := 4;
    END_IF
    GVL.bTrip := TRUE;
END_IF
IF GVL.bTrip THEN
    bDrive2On2 := FALSE; // Controlword bit 15
    bDrive2Enable2 := FALSE; // Controlword bit 14
    bDrive2RstHalt2 := FALSE; // Controlword bit 13
    GVL.wCtrlWord2 := 0;
    // the left drive ran earlier in this cycle: its control word is cleared here as well
    // (DriveCommandsLeft clears its own switches from the next cycle on)
    GVL.wCtrlWord1 := 0;
END_IF
END_PROGRAM
