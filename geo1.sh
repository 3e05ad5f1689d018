# true geometry of seed 1
Ap=0.001598798470977987; Ar=0.00019611283335357354
Aa=$(python3 -c "print($Ap-$Ar)")
GEO="--set rebound.A=${Aa}m^2 --set comp_p.A=${Ap}m^2 --set comp_f.A=${Ap}m^2 --set gas.A=${Ap}m^2 --set leakage.D=45.12mm --set atm.F=$(python3 -c "print(-101325*$Ar)")N"
