// Carriage encoder to surge in metres, pull-out and start ramp (thesis appendix C.5), corrected.
PROGRAM ReadSurgePos
VAR
LM10 AT %I* : UDINT;
Surge, temp, temp2, fVal : LREAL;
diTime : UDINT;
fValue : LREAL := 0;
fAmp : LREAL := 0.5;
fPeriod : LREAL := 80;
GOGO : BOOL;

//Rampfactor
teller : LREAL;
rampstep : UDINT := 10000;
EMT : BOOL := TRUE;
PULLOUT, zero : BOOL;
// Added: the pull-out increment per cycle (the listing wrote 0.001 m in the code)
pulloutStep : LREAL := 0.001;
// Added: the ramp restarts when RTHMT starts (the listing ramped from PLC start only)
runEdge : R_TRIG;
END_VAR

//SurgePos conversion to meter [m]
temp := UDINT_TO_LREAL(LM10);
temp2 := EXPT(2, 32) - 1000000;

IF temp > temp2 THEN
  GVL.SurgePosLM10 := (EXPT(2, 32) - temp) * EXPT(10, -6);
ELSE
  GVL.SurgePosLM10 := - temp * EXPT(10, -6);
END_IF

// listing: three independent IFs, so EMT (TRUE by default) overwrote PULLOUT and zero;
// PULLOUT and zero now take precedence over EMT
IF PULLOUT = TRUE THEN
  GVL.Surgepos := GVL.Surgepos + pulloutStep;
  GVL.FromPlc := GVL.Surgepos;
ELSIF zero = TRUE THEN
  GVL.Surgepos := fValue;
  GVL.FromPlc := GVL.Surgepos;
ELSIF EMT = TRUE THEN
  // Added: in water the floater's surge comes from optical tracking (ReadTracking), not the
  // carriage encoder (thesis ch. 10, further work)
  // Added: or from the package's fused chain (GVL.bUseFused, rigs/hull ReadMotion)
  IF GVL.bUseQTM AND GVL.bUseFused THEN
    GVL.Surgepos := GVL.SurgePosFused;
  ELSIF GVL.bUseQTM THEN
    GVL.Surgepos := GVL.SurgePosQTM;
  ELSE
    GVL.Surgepos := GVL.SurgePosLM10;
  END_IF
  GVL.FromPlc := GVL.Surgepos;
END_IF

// listing: IF diTime > 1000000 THEN diTime := 0; END_IF -- but teller was never reset, so
// every 1 000 001 cycles (16.7 min) the ramp ran again from teller = rampstep and rampfactor
// climbed from 1 to 2 over the next rampstep cycles. diTime now stops counting once the ramp
// is over; nothing else reads it.

runEdge(CLK := GVL.runRHTMT);
IF runEdge.Q THEN
  diTime := 0;
  teller := 0;
END_IF

IF diTime < rampstep THEN
  diTime := diTime + 1;
END_IF
//Rampfactor
IF diTime < rampstep THEN
  teller := teller + 1;
  GVL.rampfactor := (teller + 1) / (UDINT_TO_LREAL(rampstep)); // listing: (rampstep) unconverted
ELSE
  GVL.rampfactor := 1.0; // listing: stayed at (rampstep)/rampstep only by luck of the count
END_IF
END_PROGRAM
