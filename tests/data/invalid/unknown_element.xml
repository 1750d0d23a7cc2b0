<?xml version="1.0"?>
<!-- Must fail schema validation: proves the schema test can fail. -->
<diagram name="invalid" format="1">
  <blok type="Sine" name="s"/>
</diagram>
