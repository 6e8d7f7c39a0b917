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
  SurgePosLM10 := (EXPT(2, 32) - temp) * EXPT(10, -6);
ELSE
  SurgePosLM10 := - temp * EXPT(10, -6);
END_IF

// listing: three independent IFs, so EMT (TRUE by default) overwrote PULLOUT and zero;
// PULLOUT and zero now take precedence over EMT
IF PULLOUT = TRUE THEN
  Surgepos := Surgepos + pulloutStep;
  FromPlc := Surgepos;
ELSIF zero = TRUE THEN
  Surgepos := fValue;
  FromPlc := Surgepos;
ELSIF EMT = TRUE THEN
  Surgepos := SurgePosLM10;
  FromPlc := Surgepos;
END_IF

IF diTime > 1000000 THEN
  diTime := 0;
END_IF

runEdge(CLK := runRHTMT);
IF runEdge.Q THEN
  diTime := 0;
  teller := 0;
END_IF

diTime := diTime + 1;
//Rampfactor
IF diTime < rampstep THEN
  teller := teller + 1;
  rampfactor := (teller + 1) / (UDINT_TO_LREAL(rampstep)); // listing: (rampstep) unconverted
ELSE
  rampfactor := 1.0; // listing: stayed at (rampstep)/rampstep only by luck of the count
END_IF
END_PROGRAM
