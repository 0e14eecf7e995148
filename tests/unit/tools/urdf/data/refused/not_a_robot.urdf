<?xml version="1.0"?>
<!-- Well-formed XML whose root is not <robot>: refused. -->
<sdf version="1.6">
  <model name="arm"/>
</sdf>
