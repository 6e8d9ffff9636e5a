<?xml version="1.0" encoding="UTF-8"?>
<xml>
 <Geometry type="TensorBSpline3" id="0">
  <Basis type="TensorBSplineBasis3">
   <Basis type="BSplineBasis" index="0">
    <KnotVector degree="2">0 0 0 0.5 1 1 1
</KnotVector>
   </Basis>
   <Basis type="BSplineBasis" index="1">
    <KnotVector degree="2">0 0 0 0.5 1 1 1
</KnotVector>
   </Basis>
   <Basis type="BSplineBasis" index="2">
    <KnotVector degree="1">0 0 1 1
</KnotVector>
   </Basis>
  </Basis>
  <coefs geoDim="3">
0 0 0
1 0 0
3 0 0
4 0 0
0 0 0.25
1 0 0.25
3 0 0.25
4 0 0.25
0 0 0.75
1 0 0.75
3 0 0.75
4 0 0.75
0 0 1
1 0 1
3 0 1
4 0 1
0 0.5 0
1 0.5 0
3 0.5 0
4 0.0 0
0 0.5 0.25
1 0.5 0.25
3 0.5 0.25
4 0.5 0.25
0 0.5 0.75
1 0.5 0.75
3 0.5 0.75
4 0.5 0.75
0 0.5 1
1 0.5 1
3 0.5 1
4 0.5 1
</coefs>
 </Geometry>
 <Geometry type="TensorNurbs2" id="1">
  <Basis type="TensorNurbsBasis3">
   <Basis type="TensorBSplineBasis3">
    <Basis type="BSplineBasis" index="0">
     <KnotVector degree="2">0 0 0 0.5 0.5 1 1 1
</KnotVector>
    </Basis>
    <Basis type="BSplineBasis" index="1">
     <KnotVector degree="2">0 0 0 0.5 1 1 1
</KnotVector>
    </Basis>
    <Basis type="BSplineBasis" index="2">
     <KnotVector degree="1">0 0 1 1
</KnotVector>
    </Basis>
   </Basis>
   <weights>
1
0.92387953251128674
1
0.92387953251128674
1
1
0.92387953251128674
1
0.9238791@0.92387953251128674
1
0.92387953251128674
1
1
0.92387953251128674
1
0.92387953251128674
1
</weights>
  </Basis>
  <coefs geoDim="3">
4 0 0
5.2426406871192857 0 0
6.1213203435596428 0 0.87867965644035761
7 0 1.757359312880718
7 0 3
4 0 0.25
5 0.25
5.9445436482630054 0.5 1.0112
5.3319891598859126
3.3494346741828651
2.2063201014153511
1.4332536252461276
1.7838821814150112
15
10.029437251522863
6.5147186257614305
2.9999999999999938
3
</coefs>
 </Geometry>
 <MultiPatch parDim="3">
  <patches type="id_range">0 1192857 0 0
6.1213203435596428 0 0.87867965644035761
7 0 1.757359312880718
7 0 3
4 0 0.25
5 0.25
5.9445436482630054 0.5 1.0112
5.3319891598859126
3.3494346741828651
2.20632010141531</patches>
  <interfaces>
0 2 1 1 1 1
  </interfaces>
  <boundary>
0 1
1 2
0 3
1 3
0 4
1 4
0 5
1 5
0 6
1 6
  </boundary>
 </MultiPatch>
</xml>
