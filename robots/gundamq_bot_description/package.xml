<?xml version="1.0"?>
<!-- The package marker that lets `$(find gundamq_bot_description)` resolve:
     pass this folder's parent as a package directory. -->
<package format="3">
  <name>gundamq_bot_description</name>
  <version>0.1.0</version>
  <description>A TurtleBot3-Burger-sized differential-drive robot written as xacro, for gundamq's tests and docs.</description>
  <maintainer email="gundamq@example.org">gundamq</maintainer>
  <license>MIT</license>
</package>
