<?xml version="1.0"?>
<robot name="mimic_hand">
  <link name="base"/>
  <link name="a1"/>
  <link name="a2"/>
  <link name="palm"/>
  <link name="k1"/>
  <link name="m1"/>
  <link name="t1"/>
  <link name="k2"/>
  <link name="slider"/>
  <link name="pad"/>
  <link name="g1"/>
  <link name="g2"/>
  <link name="g3"/>
  <link name="free1"/>
  <link name="free2"/>
  <joint name="arm1" type="revolute"><parent link="base"/><child link="a1"/><origin xyz="-0.168889 -0.193568 0.289277" rpy="0.207256 -0.448948 -0.807077"/><axis xyz="-0.833887 -0.392232 0.388313"/><limit lower="-2.5" upper="2.0" effort="1" velocity="1"/></joint>
  <joint name="arm2" type="continuous"><parent link="a1"/><child link="a2"/><origin xyz="0.177956 0.062349 0.012239" rpy="0.811357 1.170669 -0.611907"/><axis xyz="-0.648283 0.749411 0.134580"/></joint>
  <joint name="arm3" type="revolute"><parent link="a2"/><child link="palm"/><origin xyz="-0.077727 -0.059057 0.010524" rpy="0.491270 0.453392 -0.113844"/><axis xyz="-0.685425 0.724160 -0.076060"/><limit lower="-2.5" upper="2.0" effort="1" velocity="1"/></joint>
  <joint name="knuckle1" type="revolute"><parent link="palm"/><child link="k1"/><origin xyz="0.144347 -0.146325 0.221788" rpy="0.801106 0.465301 0.958446"/><axis xyz="-0.881489 -0.457095 0.118495"/><limit lower="-2.5" upper="2.0" effort="1" velocity="1"/></joint>
  <joint name="middle1" type="revolute"><parent link="k1"/><child link="m1"/><origin xyz="0.101013 0.038506 0.235078" rpy="-1.084570 0.418726 -0.536374"/><axis xyz="0.158842 0.866986 0.472340"/><limit lower="-2.5" upper="2.0" effort="1" velocity="1"/><mimic joint="knuckle1" multiplier="-1.05851325" offset="0.72349796"/></joint>
  <joint name="tip1" type="revolute"><parent link="m1"/><child link="t1"/><origin xyz="0.158924 0.004018 -0.010511" rpy="0.422720 -0.501107 -0.263611"/><axis xyz="0.998636 -0.047408 -0.021859"/><limit lower="-2.5" upper="2.0" effort="1" velocity="1"/><mimic joint="middle1" multiplier="0.5" offset="-0.1"/></joint>
  <joint name="knuckle2" type="revolute"><parent link="palm"/><child link="k2"/><origin xyz="-0.069639 -0.098872 0.188761" rpy="0.640542 0.475473 1.035484"/><axis xyz="0.049576 -0.740725 0.669977"/><limit lower="-2.5" upper="2.0" effort="1" velocity="1"/><mimic joint="knuckle1"/></joint>
  <joint name="slider" type="prismatic"><parent link="palm"/><child link="slider"/><origin xyz="0.019618 0.141646 0.181280" rpy="0.409523 1.136053 0.390269"/><axis xyz="-0.951612 0.024112 -0.306354"/><limit lower="-0.05" upper="0.08" effort="1" velocity="1"/></joint>
  <joint name="pad2" type="prismatic"><parent link="k2"/><child link="pad"/><origin xyz="0.093978 0.167153 0.320636" rpy="-0.236058 0.834082 -0.758482"/><axis xyz="-0.062378 0.368947 0.927355"/><limit lower="-0.05" upper="0.08" effort="1" velocity="1"/><mimic joint="slider" multiplier="-1.0" offset="0.01"/></joint>
  <joint name="grip" type="revolute"><parent link="palm"/><child link="g1"/><origin xyz="-0.078768 -0.108796 0.119075" rpy="-0.007282 0.491792 -0.290124"/><axis xyz="0.358745 -0.279275 0.890678"/><limit lower="-2.5" upper="2.0" effort="1" velocity="1"/></joint>
  <joint name="grip_a" type="revolute"><parent link="g1"/><child link="g2"/><origin xyz="0.155123 0.104936 0.268216" rpy="-0.032805 0.643366 0.794590"/><axis xyz="0.573894 0.562044 -0.595611"/><limit lower="-2.5" upper="2.0" effort="1" velocity="1"/><mimic joint="grip" multiplier="1.0" offset="0.0"/></joint>
  <joint name="grip_b" type="revolute"><parent link="g2"/><child link="g3"/><origin xyz="0.046786 0.052020 0.196139" rpy="0.107518 -0.718009 -0.138311"/><axis xyz="0.518958 -0.821256 -0.237111"/><limit lower="-2.5" upper="2.0" effort="1" velocity="1"/><mimic joint="grip" multiplier="-1.0" offset="0.0"/></joint>
  <joint name="free_a" type="revolute"><parent link="palm"/><child link="free1"/><origin xyz="0.109892 -0.162960 0.052198" rpy="0.277519 -0.686302 -0.297729"/><axis xyz="0.046857 -0.987834 -0.148288"/><limit lower="-2.5" upper="2.0" effort="1" velocity="1"/><mimic joint="no_such_joint" multiplier="2.0" offset="0.3"/></joint>
  <joint name="free_b" type="revolute"><parent link="free1"/><child link="free2"/><origin xyz="-0.003579 -0.039400 0.034203" rpy="0.160264 -1.044453 -1.105211"/><axis xyz="-0.832611 -0.310471 -0.458659"/><limit lower="-2.5" upper="2.0" effort="1" velocity="1"/></joint>
</robot>
