// The floater's surge from the optical tracker and an IMU on the hull, fused (issue 32): a
// third-order observer of surge, surge velocity and the accelerometer's bias, driven every
// cycle by the IMU's specific force (gravity taken out with the fused pitch) and corrected by
// each accepted optical frame against the estimate at the frame's capture instant (the
// frame's latency, fFrameLatency_s, looked up in a history of the estimate), so that the
// output carries neither the frames' staircase nor their latency. The optical frames fix
// the low frequencies, the IMU the high ones; the crossover is fBandwidth_Hz (the
// observer's triple pole, gains 3 w, 3 w^2, w^3 per second of frames). Pitch: the gyro's rate
// integrated, pulled to the tracker's pitch with a first-order crossover fPitchCrossover_Hz.
// Valid while the latency is below the history (255 cycles). Every number is a parameter
// the twin writes from rthmt_mj/rig/fusion.py (FusionConfig) at start-up, as an operator sets
// them in TwinCAT; bEnable = FALSE passes the newest tracked frame on, held.
FUNCTION_BLOCK FB_SurgeFusion
VAR_INPUT
    nFrame : UDINT; // the tracker's frame counter: a new value is a new frame
    fOptX_m : LREAL; // the frame's surge, NaN when the body is not tracked
    fOptPitch_rad : LREAL; // the frame's pitch
    fResidual_mm : LREAL; // the frame's 6D residual, NaN when not tracked
    nImuSample : UDINT; // the IMU's sample counter: a new value is a new sample
    fAccX_m_per_s2 : LREAL; // specific force along the body's x axis
    fGyroY_rad_per_s : LREAL; // pitch rate
    bEnable : BOOL := TRUE;
    fCycle_s : LREAL := 0.001;
    fBandwidth_Hz : LREAL := 0.5;
    fPitchCrossover_Hz : LREAL := 0.2;
    fFrameLatency_s : LREAL := 0.007;
    fImuLatency_s : LREAL := 0.0035; // sample to use: latency, half a sample held, half a cycle
    fMaxResidual_mm : LREAL := 2.0;
    fGate_m : LREAL := 0.01;
    nHoldCycles : UDINT := 60;
END_VAR
VAR_OUTPUT
    fSurge_m : LREAL; // fused surge (0 until the first accepted frame)
    fVel_m_per_s : LREAL;
    fBias_m_per_s2 : LREAL; // the accelerometer's bias as estimated
    fPitch_rad : LREAL;
    bValid : BOOL;
    bHold : BOOL; // no accepted frame for more than nHoldCycles: the IMU alone carries it
    nAccepted : UDINT;
    nRejected : UDINT;
    nLost : UDINT;
END_VAR
VAR
    aHist : ARRAY[0..255] OF LREAL; // the last 256 cycles' estimate less fCorrSum then
    fCorrSum : LREAL; // the sum of the frames' corrections so far
    iNew : INT;
    iThen : INT;
    nLatCycles : INT;
    nLastFrame : UDINT;
    nLastImu : UDINT;
    nSince : UDINT;
    fX : LREAL;
    fV : LREAL;
    fAccLatest : LREAL;
    fGyroLatest : LREAL;
    fAccWorld : LREAL;
    fErr : LREAL;
    fFrameGap_s : LREAL;
    fW : LREAL;
    fDx : LREAL;
    bGood : BOOL;
END_VAR

IF nImuSample <> nLastImu THEN
    nLastImu := nImuSample;
    fAccLatest := fAccX_m_per_s2;
    fGyroLatest := fGyroY_rad_per_s;
END_IF
IF nSince < 4294967295 THEN
    nSince := nSince + 1;
END_IF

IF bValid AND bEnable THEN
    fPitch_rad := fPitch_rad + fGyroLatest * fCycle_s;
    // f_x = a_x cos(theta) - (a_z + g) sin(theta), heave acceleration left out
    fAccWorld := (fAccLatest + 9.81 * SIN(fPitch_rad)) / COS(fPitch_rad) - fBias_m_per_s2;
    fX := fX + fV * fCycle_s + 0.5 * fAccWorld * fCycle_s * fCycle_s;
    fV := fV + fAccWorld * fCycle_s;
END_IF
iNew := (iNew + 1) MOD 256;
aHist[iNew] := fX - fCorrSum;

IF nFrame <> nLastFrame THEN
    nLastFrame := nFrame;
    // NaN compares unequal to itself: the body was not tracked in this frame
    bGood := (fOptX_m = fOptX_m) AND (fResidual_mm = fResidual_mm) AND (fOptPitch_rad = fOptPitch_rad);
    IF NOT bGood THEN
        nLost := nLost + 1;
    ELSIF NOT bValid OR NOT bEnable THEN
        // the history held 0 - 0 until now: with fCorrSum it reads the first frame's surge
        fX := fOptX_m;
        fCorrSum := fOptX_m;
        fV := 0.0;
        fPitch_rad := fOptPitch_rad;
        bValid := TRUE;
        nSince := 0;
        nAccepted := nAccepted + 1;
    ELSE
        // the observer runs fImuLatency_s behind (its IMU samples are that old): the frame's
        // capture instant is fFrameLatency_s - fImuLatency_s back in its history
        nLatCycles := LREAL_TO_INT((fFrameLatency_s - fImuLatency_s) / fCycle_s);
        IF nLatCycles > 255 THEN
            nLatCycles := 255;
        ELSIF nLatCycles < 0 THEN
            nLatCycles := 0;
        END_IF
        iThen := (iNew - nLatCycles + 256) MOD 256;
        fErr := fOptX_m - (aHist[iThen] + fCorrSum);
        // the innovation gate holds while frames come; after nHoldCycles without one (the
        // IMU alone may have drifted) the next good-residual frame is taken
        IF fResidual_mm > fMaxResidual_mm OR (ABS(fErr) > fGate_m AND nSince <= nHoldCycles) THEN
            nRejected := nRejected + 1;
        ELSE
            fFrameGap_s := UDINT_TO_LREAL(nSince) * fCycle_s;
            IF fFrameGap_s > 0.1 THEN
                fFrameGap_s := 0.1; // after a dropout the correction is one 10 Hz frame's
            END_IF
            fW := 2.0 * 3.141592653589793 * fBandwidth_Hz;
            fDx := 3.0 * fW * fFrameGap_s * fErr;
            fX := fX + fDx;
            fV := fV + 3.0 * fW * fW * fFrameGap_s * fErr;
            fBias_m_per_s2 := fBias_m_per_s2 - fW * fW * fW * fFrameGap_s * fErr;
            // the estimates after the capture instant move with it: the history is read
            // with every correction made since (fCorrSum), no loop over it
            fCorrSum := fCorrSum + fDx;
            fPitch_rad := fPitch_rad + (1.0 - EXP(-2.0 * 3.141592653589793 * fPitchCrossover_Hz * fFrameGap_s)) * (fOptPitch_rad - fPitch_rad);
            nSince := 0;
            nAccepted := nAccepted + 1;
        END_IF
    END_IF
END_IF
bHold := nSince > nHoldCycles;
IF bEnable THEN
    fSurge_m := fX + fV * fImuLatency_s; // brought from the observer's time to the present
ELSE
    fSurge_m := fX;
END_IF
fVel_m_per_s := fV;
END_FUNCTION_BLOCK
