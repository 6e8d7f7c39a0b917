// Environmental drive set point (thesis appendix C.7), completed.
PROGRAM EnvironmentalForcing // listing: Enviromentalforcing
VAR
    fAmp : LREAL := 3000000;
    diTime : DINT;
    fPeriod : LREAL := 5;
    fVal : LREAL;
    TurnOnWaves : BOOL;
    // Added: a force series instead of the sine (bit), set by the twin each cycle
    bSeries : BOOL := FALSE;
    fSeriesPos : LREAL;
    wavesEdge : R_TRIG;
    // Added: waves turned off in a run ramp the set point to rest over RampDownCycles (1 ms
    // each) from where it stood, instead of the one-cycle jump appendix E warns about
    // [choice: 2 s, under half the 5 s wave period, ~0.15 m/s at the 0.3 m amplitude]
    RampDownCycles : DINT := 2000;
    wavesOffEdge : F_TRIG;
    fValOff : LREAL;
    diDown : DINT;
END_VAR

// Added: diTime restarts when the waves are turned on (appendix E: 'diTime should be set
// to zero ... else a sudden step response will occur')
wavesEdge(CLK := TurnOnWaves);
IF wavesEdge.Q THEN
    diTime := 0;
END_IF
wavesOffEdge(CLK := TurnOnWaves);
IF wavesOffEdge.Q THEN
    fValOff := fVal;
    diDown := 0;
END_IF

IF TurnOnWaves = TRUE THEN
    diTime := diTime + 1;
    IF bSeries THEN
        // Added: a NaN in the series trips the rig (cause 8) and the set point holds
        IF fSeriesPos <> fSeriesPos THEN
            IF NOT GVL.bTrip THEN
                GVL.TripCause := 8;
            END_IF
            GVL.bTrip := TRUE;
        ELSE
            fVal := fSeriesPos;
        END_IF
    ELSE
        fVal := fAmp * SIN(6.28 * 0.001 * DINT_TO_REAL(diTime) / fPeriod);
    END_IF
    // Pos in mm, loop time is 1 ms
ELSIF diDown < RampDownCycles THEN
    // listing: fVal kept its last value; now it ramps from there to rest (see RampDownCycles)
    diDown := diDown + 1;
    fVal := fValOff * (1.0 - DINT_TO_LREAL(diDown) / DINT_TO_LREAL(RampDownCycles));
ELSE
    fVal := 0;
END_IF
// listing: fVal reached no drive; it is the right drive's set point (counts)
GVL.motorpos2 := fVal;
END_PROGRAM
